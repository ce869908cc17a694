#!/usr/bin/env bash
# Starts `mpseq serve --preload examples/tictactoe` on a free loopback port and runs soak.py against
# it. Usage: tests/faults/soak.sh [seconds=60]
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$(mpseq_binary "$ROOT")" || exit 1
WORK="$(mktemp -d /tmp/mpseq-soak.XXXXXX)"
trap 'mpseq_stop_all; rm -rf "$WORK"' EXIT
mpseq_start S "$BIN" "$WORK/data" "$WORK/server.log" --preload "$ROOT/examples/tictactoe" --log-level warn || exit 1
python3 "$ROOT/tests/faults/soak.py" --port "$S_PORT" --pid "$S_PID" --seconds "${1:-60}"
status=$?
if grep -q '"level":"\(error\|critical\)"' "$WORK/server.log"; then
  echo "soak: the server logged errors:"; grep '"level":"\(error\|critical\)"' "$WORK/server.log" | head -n 5
fi
exit "$status"
