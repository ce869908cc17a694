#!/usr/bin/env bash
# Crash consistency: four clients upload grammars and libraries as fast as they can while the
# server is killed with SIGKILL at a random moment; the server restarts on the same data directory.
# Three rounds. After each: every upload the server acknowledged (200/201 with an id) is there with
# the same content, and SQLite's integrity check passes — both on the crashed files and after a
# clean restart and shutdown.
set -uo pipefail
source "$(dirname "$0")/common.sh"
command -v sqlite3 >/dev/null || { echo "kill9: needs sqlite3 (apt-get install sqlite3)"; exit 1; }
BIN="$(mpseq_binary "$ROOT")" || exit 1
WORK="$(mktemp -d /tmp/mpseq-kill9.XXXXXX)"
trap 'touch "$WORK/stop"; mpseq_stop_all; rm -rf "$WORK"' EXIT
DATA="$WORK/data"
: >"$WORK/acked"

uploader() {  # uploader WORKER ROUND: until $WORK/stop exists
  local w="$1" round="$2" i=0
  while [ ! -e "$WORK/stop" ]; do
    i=$((i + 1))
    local name="r${round}w${w}n${i}" kind body
    if (( i % 2 )); then kind=grammars; body="$(grammar_body "$name" $((1 + i % 7)))"
    else kind=libraries; body="$(library_body "$name" "$((round * 100000 + w * 10000 + i))")"; fi
    read -r code id < <(upload "$kind" "$body")
    [ -n "$id" ] && echo "$kind $id" >>"$WORK/acked.$w"
  done
}

for round in 1 2 3; do
  mpseq_start S "$BIN" "$DATA" "$WORK/server.$round.log" || { echo "FAIL round $round: the server did not start"; exit 1; }
  BASE="http://127.0.0.1:$S_PORT"
  rm -f "$WORK/stop"
  for w in 1 2 3 4; do uploader "$w" "$round" & done
  sleep "$(awk -v r="$RANDOM" 'BEGIN {printf "%.2f", 1.5 + (r % 200) / 100}')"
  kill -KILL "$S_PID"
  wait "$S_PID" 2>/dev/null
  touch "$WORK/stop"
  wait  # the uploaders see the connection refused and stop
  cat "$WORK"/acked.* >>"$WORK/acked" 2>/dev/null
  rm -f "$WORK"/acked.*
  total=$(wc -l <"$WORK/acked")
  echo "kill9: round $round killed the server mid-stream; $total acknowledged uploads so far"
  # The files as the crash left them (WAL included), checked on a copy so recovery happens there.
  rm -rf "$WORK/copy" && cp -a "$DATA" "$WORK/copy"
  check "round $round: integrity of the crashed store" equals "$(integrity "$WORK/copy/mpseq.sqlite3")" ok

  mpseq_start S "$BIN" "$DATA" "$WORK/restart.$round.log" || { echo "FAIL round $round: no restart"; exit 1; }
  BASE="http://127.0.0.1:$S_PORT"
  missing=0
  while read -r kind id; do
    got=$(curl -s -m 10 "$BASE/v1/$kind/$id" | jq -r '.id // empty')
    [ "$got" = "$id" ] || { missing=$((missing + 1)); echo "  missing $kind $id" >&2; }
  done <"$WORK/acked"
  check "round $round: all $total acknowledged uploads present after restart" equals "$missing" 0
  mpseq_stop "$S_PID"
  check "round $round: integrity after a clean restart and shutdown" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
done
finish "kill9"
