# Shell helpers (sourced) for scripts that run the real `mpseq serve` on loopback: bench/load.sh,
# tests/nginx/run.sh, tests/faults/*.sh. Every server started here listens on 127.0.0.1 with a port
# the kernel chose (--port 0, read back from the "ready" log line) and is stopped by the caller's
# EXIT trap (mpseq_stop_all), so nothing outlives the script.

MPSEQ_STARTED_PIDS=()

# mpseq_start VAR BINARY DATA_DIR LOG_FILE [extra serve args...]
# Starts a server, waits until it is ready (at most 30 s), and sets VAR_PID and VAR_PORT.
mpseq_start() {
  local var="$1" binary="$2" data_dir="$3" log="$4"
  shift 4
  mkdir -p "$data_dir"
  "$binary" serve --host 127.0.0.1 --port 0 --data-dir "$data_dir" "$@" >"$log" 2>&1 &
  local pid=$!
  MPSEQ_STARTED_PIDS+=("$pid")
  local port=""
  for _ in $(seq 1 300); do
    if ! kill -0 "$pid" 2>/dev/null; then
      echo "mpseq_start: the server exited during start; its log:" >&2
      tail -n 20 "$log" >&2
      return 1
    fi
    port=$(grep -m1 '"msg":"ready"' "$log" 2>/dev/null | grep -o '"port":[0-9]*' | cut -d: -f2 || true)
    [ -n "$port" ] && break
    sleep 0.1
  done
  if [ -z "$port" ]; then
    echo "mpseq_start: not ready after 30 s; its log:" >&2
    tail -n 20 "$log" >&2
    return 1
  fi
  printf -v "${var}_PID" '%s' "$pid"
  printf -v "${var}_PORT" '%s' "$port"
}

# mpseq_stop PID [signal=TERM]: signals the server and waits (at most 40 s, then KILL).
mpseq_stop() {
  local pid="$1" sig="${2:-TERM}"
  kill -0 "$pid" 2>/dev/null || return 0
  kill "-$sig" "$pid" 2>/dev/null || true
  for _ in $(seq 1 400); do
    kill -0 "$pid" 2>/dev/null || { wait "$pid" 2>/dev/null || true; return 0; }
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

# Stops every server this script started (for `trap mpseq_stop_all EXIT`).
mpseq_stop_all() {
  local pid
  for pid in "${MPSEQ_STARTED_PIDS[@]}"; do mpseq_stop "$pid"; done
}

# Resident set size (VmRSS) and its peak (VmHWM) of PID, in KiB.
mpseq_rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }
mpseq_peak_rss_kib() { awk '/^VmHWM:/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }

# A free TCP port on 127.0.0.1 for programs that cannot take port 0 (nginx): one the kernel hands
# out for an ephemeral bind, released at once. Racy in principle, fine on a test machine.
mpseq_free_port() {
  if command -v python3 >/dev/null; then
    python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
    return
  fi
  local port
  while :; do
    port=$(( 20000 + RANDOM % 30000 ))
    ss -Htln "sport = :$port" | grep -q . || { echo "$port"; return; }
  done
}

# The build's mpseq binary: $MPSEQ_BIN, else build/mpseq.
mpseq_binary() {
  local root="$1"
  local bin="${MPSEQ_BIN:-$root/build/mpseq}"
  if [ ! -x "$bin" ]; then
    echo "no mpseq binary at $bin: build it first (scripts/setup.sh build) or set MPSEQ_BIN" >&2
    return 1
  fi
  printf '%s\n' "$bin"
}

# mpseq_bench_server ROOT NAME [serve args...]: the bench scripts' server. Makes $WORK (removed on
# exit, after the servers are stopped), copies the web UI into $WORK/web so that a move's answer can
# be served beside it as a static file, and starts `serve --preload examples/tictactoe` with request
# logs at warn level (one line a request would measure the log): SERVER_PID, SERVER_PORT, BASE.
mpseq_bench_server() {
  local root="$1" name="$2"
  shift 2
  local bin
  bin="$(mpseq_binary "$root")"
  WORK="$(mktemp -d "/tmp/mpseq-$name.XXXXXX")"
  trap 'mpseq_stop_all; rm -rf "$WORK"' EXIT
  cp -r "$root/server/web" "$WORK/web"
  mpseq_start SERVER "$bin" "$WORK/data" "$WORK/server.log" --preload "$root/examples/tictactoe" \
    --log-level warn --web-dir "$WORK/web" "$@"
  BASE="http://127.0.0.1:$SERVER_PORT"
  BIN="$bin"
}

# mpseq_inline_sequence_body BASE_URL OUT_FILE [seed=1]
# Writes a sequence request that carries the server's preloaded grammar and library inline (ids
# dropped) with a scene from the tic-tac-toe layout: start at home, pick stone 0, place it on field 4.
mpseq_inline_sequence_body() {
  local base="$1" out="$2" seed="${3:-1}"
  local tmp
  tmp="$(mktemp -d)"
  local grammar_id library_id
  grammar_id=$(curl -sf "$base/v1/grammars" | jq -r '(.items // .grammars // .)[0].id')
  library_id=$(curl -sf "$base/v1/libraries" | jq -r '(.items // .libraries // .)[0].id')
  curl -sf -H 'Accept: application/json' "$base/v1/grammars/$grammar_id" | jq 'del(.id)' >"$tmp/grammar.json"
  curl -sf "$base/v1/libraries/$library_id" | jq 'del(.id)' >"$tmp/library.json"
  curl -sf "$base/v1/tictactoe/layout" >"$tmp/layout.json"
  jq -n --slurpfile g "$tmp/grammar.json" --slurpfile l "$tmp/library.json" --slurpfile lay "$tmp/layout.json" \
    --argjson seed "$seed" '
    {grammar: $g[0], library: $l[0], transition: $lay[0].home, viapoints: [],
     targets: {stone: [{point: $lay[0].stones[0].point, label: $lay[0].stones[0].label}],
              field: [{point: $lay[0].fields[4].point, label: $lay[0].fields[4].label}]},
     mode: "sample", n: 1, seed: $seed}' >"$out"
  local status=$?
  rm -rf "$tmp"
  return $status
}
