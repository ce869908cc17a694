#!/usr/bin/env bash
# The move's ceiling against /healthz, alternated on one server: GET /healthz, GET of a move's own
# answer served as a static file (bench/wrk/static_answer.lua: the bytes of a move without any of its
# work, so what no move can beat) and POST /v1/tictactoe/move, round after round at the same
# connection count. Prints requests/s, p99 and shed (non-2xx) answers per run, and the two ratios
# the issue's throughput target turns on: static / healthz and move / static.
#
# Usage: bench/ceiling.sh [--rounds N=2] [--duration S=5] [--connections C=32] [-- serve args]
# Environment: MPSEQ_BIN (default build/mpseq). Traffic goes to 127.0.0.1 only; the server is
# stopped on exit.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
source "$ROOT/scripts/lib/mpseq_serve.sh"

rounds=2
duration=5
conns=32
serve_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --connections) conns="$2"; shift 2 ;;
    --) shift; serve_args=("$@"); break ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
for tool in wrk curl; do
  command -v "$tool" >/dev/null || { echo "ceiling.sh needs $tool (apt-get install $tool)" >&2; exit 2; }
done
mpseq_bench_server "$ROOT" ceiling "${serve_args[@]}"
curl -sf -H 'Content-Type: application/json' -d '{"board": "X........", "seed": 1}' \
  -o "$WORK/web/move_answer.json" "$BASE/v1/tictactoe/move"
echo "ceiling: $BIN serve ${serve_args[*]} on $BASE; answer $(wc -c <"$WORK/web/move_answer.json") bytes;" \
     "$conns connections, ${duration}s a run"
export WRK_SCRIPT_DIR="$ROOT/bench/wrk" WRK_BOARDS="X........,....X....,X...O...X,X.O.X....,..X.O.X..,XO..X...."

# measure SCRIPT -> "rps p99_ms non_2xx" from report.lua's RESULT line
measure() {
  local line
  line=$(wrk -t2 -c"$conns" -d"${duration}s" --timeout 2s -s "$ROOT/bench/wrk/$1" "$BASE" | grep '^RESULT')
  local -A r=()
  local kv
  for kv in ${line#RESULT }; do r[${kv%%=*}]="${kv#*=}"; done
  echo "${r[rps]} ${r[p99_ms]} ${r[errors_status]}"
}

for round in $(seq 1 "$rounds"); do
  read -r h_rps h_p99 _ < <(measure healthz.lua)
  read -r s_rps s_p99 s_shed < <(measure static_answer.lua)
  read -r m_rps m_p99 m_shed < <(measure tictactoe_move.lua)
  awk -v r="$round" -v h="$h_rps" -v hp="$h_p99" -v s="$s_rps" -v sp="$s_p99" -v ss="$s_shed" \
      -v m="$m_rps" -v mp="$m_p99" -v ms="$m_shed" 'BEGIN {
    printf "round %s: /healthz %.0f (p99 %s ms)  static answer %.0f (p99 %s ms, %s shed)  move %.0f (p99 %s ms, %s shed)  static/healthz %.2f  move/static %.2f\n",
           r, h, hp, s, sp, ss, m, mp, ms, s / h, m / s }'
done
