#!/usr/bin/env bash
# The deployment of docker/compose.yaml without Docker: two `mpseq serve` replicas and Debian's nginx
# on loopback, nginx running docker/nginx.conf unchanged (only the two included files that say where
# it listens and where the replicas are differ), and requests driven through it: health, the
# tic-tac-toe move, inline-resource sequence requests served by both replicas, content-addressed
# uploads, the proxy's limits (body, headers, chunked bodies, underscore headers), request ids, and
# failover when a replica is killed. Ends with "N passed, N failed"; exit 1 on any failure.
# Usage: tests/nginx/run.sh        (MPSEQ_BIN overrides build/mpseq; installs nginx when missing)
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
source "$ROOT/scripts/lib/mpseq_serve.sh"

if ! command -v nginx >/dev/null && ! [ -x /usr/sbin/nginx ]; then
  echo "nginx test: installing Debian's nginx"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nginx
fi
NGINX="$(command -v nginx || echo /usr/sbin/nginx)"
BIN="$(mpseq_binary "$ROOT")" || exit 1
WORK="$(mktemp -d /tmp/mpseq-nginx-test.XXXXXX)"
NGINX_PID=""
cleanup() {
  [ -n "$NGINX_PID" ] && kill -QUIT "$NGINX_PID" 2>/dev/null && wait "$NGINX_PID" 2>/dev/null
  mpseq_stop_all
  rm -rf "$WORK"
}
trap cleanup EXIT

passed=0
failed=0
check() {  # check NAME COMMAND...: passes when the command succeeds
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); echo "PASS $name"; else failed=$((failed + 1)); echo "FAIL $name"; fi
}
equals() { [ "$1" = "$2" ] || { echo "  expected '$2', got '$1'" >&2; return 1; }; }

mpseq_start A "$BIN" "$WORK/data-a" "$WORK/a.log" --preload "$ROOT/examples/tictactoe" || exit 1
mpseq_start B "$BIN" "$WORK/data-b" "$WORK/b.log" --preload "$ROOT/examples/tictactoe" || exit 1

# The same nginx.conf as docker/; only the two included files differ.
mkdir -p "$WORK/nginx"
cp "$ROOT/docker/nginx.conf" "$WORK/nginx/nginx.conf"
PROXY_PORT="$(mpseq_free_port)"
echo "listen 127.0.0.1:$PROXY_PORT;" >"$WORK/nginx/mpseq-listen.conf"
cat >"$WORK/nginx/mpseq-upstreams.conf" <<CONF
server 127.0.0.1:$A_PORT max_fails=2 fail_timeout=5s;
server 127.0.0.1:$B_PORT max_fails=2 fail_timeout=5s;
CONF
"$NGINX" -t -q -p "$WORK/nginx" -c "$WORK/nginx/nginx.conf" -g "pid $WORK/nginx/nginx.pid;" || exit 1
"$NGINX" -p "$WORK/nginx" -c "$WORK/nginx/nginx.conf" -g "daemon off; pid $WORK/nginx/nginx.pid;" \
  >"$WORK/access.log" 2>"$WORK/error.log" &
NGINX_PID=$!
P="http://127.0.0.1:$PROXY_PORT"
for _ in $(seq 1 50); do curl -sf -o /dev/null "$P/nginx-healthz" && break; sleep 0.1; done
echo "nginx test: nginx on $P, replicas on :$A_PORT and :$B_PORT"

code() { curl -s -o /dev/null -w '%{http_code}' "$@"; }
# Which replica answered each request: nginx's access log names the upstream address.
served_by() { grep -c "\"upstream\":\"127.0.0.1:$1\"" "$WORK/access.log"; }

check "proxy liveness /nginx-healthz" equals "$(code "$P/nginx-healthz")" 200
check "GET /healthz through the proxy" equals "$(code "$P/healthz")" 200
check "GET /readyz through the proxy" equals "$(code "$P/readyz")" 200
check "POST /v1/tictactoe/move through the proxy" equals \
  "$(code -H 'Content-Type: application/json' -d '{"board": "X........", "seed": 3}' "$P/v1/tictactoe/move")" 200

# Inline-resource sequence requests: either replica can serve them, and both do.
mpseq_inline_sequence_body "http://127.0.0.1:$A_PORT" "$WORK/sequence.json" 5
before_a=$(served_by "$A_PORT"); before_b=$(served_by "$B_PORT")
statuses=""
for i in $(seq 1 20); do
  jq --argjson s "$i" '.seed = $s' "$WORK/sequence.json" >"$WORK/seq_$i.json"
  statuses+="$(code -H 'Content-Type: application/json' --data-binary @"$WORK/seq_$i.json" "$P/v1/sequences") "
done
sleep 0.2  # the access log is written after the response
check "20 inline sequence requests all 201" equals "$(tr ' ' '\n' <<<"$statuses" | grep -c '^201$')" 20
check "replica A served inline sequence requests" test $(( $(served_by "$A_PORT") - before_a )) -gt 0
check "replica B served inline sequence requests" test $(( $(served_by "$B_PORT") - before_b )) -gt 0
# The same request with the same seed gives the same sequence whichever replica answers.
curl -s -H 'Content-Type: application/json' --data-binary @"$WORK/seq_1.json" "$P/v1/sequences" | jq -c '.sequences' >"$WORK/r1"
curl -s -H 'Content-Type: application/json' --data-binary @"$WORK/seq_1.json" "$P/v1/sequences" | jq -c '.sequences' >"$WORK/r2"
check "same seed, same sequences on both replicas" cmp -s "$WORK/r1" "$WORK/r2"

# Content-addressed uploads: the same grammar uploaded through the proxy twice lands on both replicas
# (round robin) under the same id, so a later GET by id works whichever replica answers.
jq '.grammar | .name = "nginx-test-grammar"' "$WORK/sequence.json" >"$WORK/grammar.json"
id1=$(curl -s -H 'Content-Type: application/json' --data-binary @"$WORK/grammar.json" "$P/v1/grammars" | jq -r .id)
id2=$(curl -s -H 'Content-Type: application/json' --data-binary @"$WORK/grammar.json" "$P/v1/grammars" | jq -r .id)
check "upload through the proxy twice: one content id" equals "$id2" "$id1"
check "the id is stored on replica A" equals "$(code "http://127.0.0.1:$A_PORT/v1/grammars/$id1")" 200
check "the id is stored on replica B" equals "$(code "http://127.0.0.1:$B_PORT/v1/grammars/$id1")" 200

# Stores of their own: something only replica A has is still found through the proxy, because a
# 404 on a read by id is asked of the next replica (docker/nginx.conf).
jq '.grammar | .name = "only-on-a"' "$WORK/sequence.json" >"$WORK/grammar_a.json"
only_a=$(curl -s -H 'Content-Type: application/json' --data-binary @"$WORK/grammar_a.json" \
              "http://127.0.0.1:$A_PORT/v1/grammars" | jq -r .id)
check "a grammar uploaded to A alone is not on B" equals "$(code "http://127.0.0.1:$B_PORT/v1/grammars/$only_a")" 404
statuses=""
for i in $(seq 1 6); do statuses+="$(code "$P/v1/grammars/$only_a") "; done
check "GET by id through the proxy finds it every time" equals "$(tr ' ' '\n' <<<"$statuses" | grep -c '^200$')" 6
# A sentence of the paper's grammar (4), which examples/tictactoe ships.
first_terminals='["pick_near", "close", "place_left", "open", "home"]'
statuses=""
for i in $(seq 1 6); do
  statuses+="$(code -H 'Content-Type: application/json' -d "{\"sequence\": $first_terminals}" \
                    "$P/v1/grammars/$only_a/parse") "
done
check "POST parse on it through the proxy answers every time" equals "$(tr ' ' '\n' <<<"$statuses" | grep -c '^200$')" 6
location=$(curl -s -D - -o /dev/null -H 'Content-Type: application/json' --data-binary @"$WORK/seq_4.json" \
                "$P/v1/sequences" | tr -d '\r' | awk -F': ' 'tolower($1) == "location" {print $2}')
statuses=""
for i in $(seq 1 6); do statuses+="$(code "$P$location") "; done
check "a sequence answer has a Location ($location)" test -n "$location"
check "a stored sequence result is found through the proxy every time ($location)" \
  equals "$(tr ' ' '\n' <<<"$statuses" | grep -c '^200$')" 6
check "an id no replica has: 404" equals "$(code "$P/v1/grammars/$(printf '0%.0s' $(seq 1 64))")" 404

# The proxy's limits answer before a replica sees the request.
head -c $((9 << 20)) /dev/zero | tr '\0' ' ' >"$WORK/big.json"
check "body over 8 MiB: 413 from nginx" equals \
  "$(code -H 'Content-Type: application/json' --data-binary @"$WORK/big.json" "$P/v1/grammars")" 413
check "a 16 KiB header: 400 from nginx" equals \
  "$(code -H "X-Padding: $(head -c 16384 /dev/zero | tr '\0' a)" "$P/healthz")" 400
check "a 10 KiB request line: 414 from nginx" equals "$(code "$P/healthz?$(head -c 10240 /dev/zero | tr '\0' a)")" 414
# A chunked upload reaches a replica with a Content-Length (a replica refuses chunked bodies itself).
check "a replica refuses a chunked body directly" test "$(code -H 'Transfer-Encoding: chunked' \
  -H 'Content-Type: application/json' --data-binary @"$WORK/seq_2.json" "http://127.0.0.1:$A_PORT/v1/sequences")" -ge 400
check "a chunked body through nginx is served" equals "$(code -H 'Transfer-Encoding: chunked' \
  -H 'Content-Type: application/json' --data-binary @"$WORK/seq_2.json" "$P/v1/sequences")" 201
# cpp-httplib would trust a client-sent REMOTE_ADDR; mpseq refuses it, and nginx drops it.
check "a replica refuses a REMOTE_ADDR header directly" test \
  "$(code -H 'REMOTE_ADDR: 127.0.0.9' "http://127.0.0.1:$A_PORT/healthz")" -ge 400
check "nginx drops a REMOTE_ADDR header" equals "$(code -H 'REMOTE_ADDR: 127.0.0.9' "$P/healthz")" 200
# One request id through both logs: the client's when valid.
check "X-Request-Id passed through and echoed" equals \
  "$(curl -s -D - -o /dev/null -H 'X-Request-Id: nginx-test-42' "$P/healthz" | tr -d '\r' |
     awk -F': ' 'tolower($1) == "x-request-id" {print $2}')" "nginx-test-42"
# nginx's gzip filter compresses 200 (and 403/404) answers only: a stored sequence read back, not
# the 201 of the POST that made it.
check "a 200 JSON answer compressed for clients that ask" equals \
  "$(curl -s -D - -o /dev/null -H 'Accept-Encoding: gzip' "$P$location" | tr -d '\r' |
     awk -F': ' 'tolower($1) == "content-encoding" {print $2}')" "gzip"

# Failover: kill replica A outright; the proxy keeps answering from B.
mpseq_stop "$A_PID" KILL
statuses=""
for i in $(seq 1 10); do
  statuses+="$(code -H 'Content-Type: application/json' --data-binary @"$WORK/seq_$i.json" "$P/v1/sequences") "
done
check "replica A killed: 10 sequence requests still 201" equals "$(tr ' ' '\n' <<<"$statuses" | grep -c '^201$')" 10
check "replica A killed: /healthz still 200" equals "$(code "$P/healthz")" 200
check "no 5xx answered to a client" equals "$(grep -c '"status":5' "$WORK/access.log")" 0

echo "nginx test: access log $(wc -l <"$WORK/access.log") lines; nginx errors:"
grep -v 'connect() failed\|upstream server temporarily disabled' "$WORK/error.log" | tail -n 5 || true
echo "nginx: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
