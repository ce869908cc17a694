#!/usr/bin/env bash
# Same-window A/B of two server builds: this machine's speed drifts by ±50 % within minutes, so two
# load runs minutes apart compare the minutes, not the builds. This alternates the builds round by
# round on the same endpoints and prints, per run, requests/s, p50/p99, non-2xx answers and the
# server's CPU per request (utime + stime from /proc/<pid>/stat over the run, divided by requests).
#
# Usage: bench/load_ab.sh OLD_BINARY NEW_BINARY [--rounds N=3] [--duration S=5]
#                         [--runs "healthz:32 tictactoe_move:32 tictactoe_move:1"]
# A run is SCRIPT:CONNECTIONS with SCRIPT one of bench/wrk/*.lua (healthz, tictactoe_move,
# sequence_inline).
# Environment: WRK_MOVE_OPTIONS as for load.sh. Traffic goes to 127.0.0.1 only; each server is
# stopped before the next starts and on exit.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
source "$ROOT/scripts/lib/mpseq_serve.sh"

[ $# -ge 2 ] || { sed -n '2,10p' "$0" >&2; exit 2; }
binaries=("$1" "$2")
shift 2
rounds=3
duration=5
runs="healthz:32 tictactoe_move:32 tictactoe_move:1"
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
for bin in "${binaries[@]}"; do
  [ -x "$bin" ] || { echo "load_ab: $bin is not an executable" >&2; exit 2; }
done
command -v wrk >/dev/null || { echo "load_ab needs wrk (apt-get install wrk)" >&2; exit 2; }

WORK="$(mktemp -d /tmp/mpseq-load-ab.XXXXXX)"
cleanup() { mpseq_stop_all; rm -rf "$WORK"; }
trap cleanup EXIT
export WRK_BOARDS="X........,....X....,X...O...X,X.O.X....,..X.O.X..,XO..X...." WRK_SCRIPT_DIR="$ROOT/bench/wrk"

cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
ticks_per_second=$(getconf CLK_TCK)

printf '%-5s %-6s %-16s %5s %10s %9s %9s %7s %12s\n' round build endpoint conns req/s p50_ms p99_ms non2xx cpu_us/req
for round in $(seq 1 "$rounds"); do
  for which in 0 1; do
    bin="${binaries[$which]}"
    label=$([ "$which" = 0 ] && echo old || echo new)
    rm -rf "$WORK/data"
    mpseq_start SERVER "$bin" "$WORK/data" "$WORK/server.log" --preload "$ROOT/examples/tictactoe" --log-level warn
    # sequence_inline.lua sends the preloaded grammar and library inline, built once from a server.
    if [[ "$runs" == *sequence_inline* && ! -f "$WORK/sequence.json" ]]; then
      mpseq_inline_sequence_body "http://127.0.0.1:$SERVER_PORT" "$WORK/sequence.json" 1
      export WRK_BODY_FILE="$WORK/sequence.json"
    fi
    for run in $runs; do
      script="${run%%:*}"
      conns="${run##*:}"
      threads=$(( conns < 2 ? 1 : 2 ))
      before=$(cpu_ticks "$SERVER_PID")
      line=$(wrk -t"$threads" -c"$conns" -d"${duration}s" --timeout 2s -s "$ROOT/bench/wrk/$script.lua" \
                 "http://127.0.0.1:$SERVER_PORT" 2>&1 | grep '^RESULT' || true)
      after=$(cpu_ticks "$SERVER_PID")
      if [ -z "$line" ]; then
        echo "load_ab: wrk gave no result for $script at $conns connections" >&2
        exit 1
      fi
      fields=$(sed 's/^RESULT //' <<<"$line")
      declare -A r=()
      for kv in $fields; do r[${kv%%=*}]="${kv#*=}"; done
      cpu_us=$(awk -v t=$((after - before)) -v hz="$ticks_per_second" -v n="${r[requests]}" \
                   'BEGIN {printf "%.0f", (n > 0 ? t / hz * 1e6 / n : 0)}')
      printf '%-5s %-6s %-16s %5s %10s %9s %9s %7s %12s\n' "$round" "$label" "$script" "$conns" "${r[rps]}" \
        "${r[p50_ms]}" "${r[p99_ms]}" "${r[errors_status]}" "$cpu_us"
      unset r
    done
    mpseq_stop "$SERVER_PID"
  done
done
