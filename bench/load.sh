#!/usr/bin/env bash
# HTTP load on the real server (issue 7): starts `mpseq serve --preload examples/tictactoe` on a free
# loopback port, drives it with wrk at 1, 8, 32 and 64 connections on GET /healthz,
# POST /v1/tictactoe/move (the default answer, and the lean one a controller asks for with "include":
# ["terminals", "weights"]) and POST /v1/sequences (grammar and library inline), and on a move's answer
# served as a static file (GET /move_answer.json: the move's ceiling, its bytes without any work), then holds 32
# connections on the move endpoint for a soak while sampling the server's memory. Prints requests/s,
# p50/p99 latency, errors and peak RSS per run, checks the issue's targets, and stops by itself.
#
# Usage: bench/load.sh [--duration S=10] [--soak S=60] [--connections "1 8 32 64"] [--out FILE]
#                      [--strict] [-- extra serve args, e.g. --http-threads 128 --threads 2]
# Environment: MPSEQ_BIN (default build/mpseq); WRK_MOVE_OPTIONS, the move requests' "options" (e.g.
# '{"trajectory_samples": 10}', to measure clients that ask for fewer samples; none by default). Traffic goes to 127.0.0.1 only; every run is bounded
# by its duration and wrk's 2 s timeout; the server is stopped on exit.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
source "$ROOT/scripts/lib/mpseq_serve.sh"

duration=10
soak=60
connections="1 8 32 64"
out=""
strict=0
serve_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --soak) soak="$2"; shift 2 ;;
    --connections) connections="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --strict) strict=1; shift ;;
    --) shift; serve_args=("$@"); break ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
for tool in wrk curl jq; do
  command -v "$tool" >/dev/null || { echo "load.sh needs $tool (apt-get install $tool)" >&2; exit 2; }
done
mpseq_bench_server "$ROOT" load "${serve_args[@]}"
echo "load: $BIN serve on $BASE (pid $SERVER_PID) ${serve_args[*]}"
echo "load: machine $(nproc) cores, $(uname -r); wrk $(wrk -v 2>&1 | head -1 | awk '{print $2}')"

# --- Bodies, built from what the server itself serves --------------------------------------------
# Moves: boards where the robot (O) is to move; those the server refuses are left out.
boards=()
for board in "X........" "....X...." "X...O...X" "X.O.X...." "..X.O.X.." "XO..X...."; do
  code=$(curl -s -o /dev/null -w '%{http_code}' -H 'Content-Type: application/json' \
              -d "{\"board\": \"$board\", \"seed\": 1}" "$BASE/v1/tictactoe/move")
  [ "$code" = 200 ] && boards+=("$board")
done
if [ ${#boards[@]} -eq 0 ]; then
  echo "load: POST /v1/tictactoe/move accepted no board; the server said:" >&2
  curl -s -H 'Content-Type: application/json' -d '{"board": "X........", "seed": 1}' "$BASE/v1/tictactoe/move" >&2
  exit 1
fi
export WRK_BOARDS
WRK_BOARDS="$(IFS=,; echo "${boards[*]}")"
# The ceiling: a move's answer as a static file (bench/wrk/static_answer.lua).
curl -s -H 'Content-Type: application/json' -d "{\"board\": \"${boards[0]}\", \"seed\": 1}" \
  -o "$WORK/web/move_answer.json" "$BASE/v1/tictactoe/move"

# The inline sequence request: the preloaded grammar and library as JSON (their ids dropped), and a
# scene from the layout — start at home, pick stone 0, place it on field 4.
mpseq_inline_sequence_body "$BASE" "$WORK/sequence.json" 1
export WRK_BODY_FILE="$WORK/sequence.json" WRK_SCRIPT_DIR="$ROOT/bench/wrk"
seq_status=$(curl -s -H 'Content-Type: application/json' --data-binary @"$WORK/sequence.json" \
                  -o "$WORK/sequence_answer.json" -w '%{http_code}' "$BASE/v1/sequences")
if [ "$seq_status" != 201 ]; then
  echo "load: POST /v1/sequences answered $seq_status:" >&2
  head -c 2000 "$WORK/sequence_answer.json" >&2
  exit 1
fi
echo "load: boards ${WRK_BOARDS}; inline sequence body $(wc -c <"$WORK/sequence.json") bytes," \
     "status $(jq -r .status "$WORK/sequence_answer.json")"

# The lean move (issue 18): what a controller asks for, the terminals and each step's conditioned weights.
LEAN_INCLUDE='["terminals", "weights"]'
lean_bytes=$(curl -s -H 'Content-Type: application/json' \
                  -d "{\"board\": \"${boards[0]}\", \"seed\": 1, \"include\": $LEAN_INCLUDE}" \
                  "$BASE/v1/tictactoe/move" | wc -c)
echo "load: a move's answer $(wc -c <"$WORK/web/move_answer.json") bytes; with \"include\": $LEAN_INCLUDE $lean_bytes bytes"

# --- Runs ----------------------------------------------------------------------------------------
# run NAME SCRIPT CONNECTIONS SECONDS [INCLUDE] -> appends "name conns rps p50 p99 errors peak_rss_mib" to
# $WORK/results; INCLUDE is the moves' "include" (WRK_MOVE_INCLUDE).
run() {
  local name="$1" script="$2" conns="$3" seconds="$4" include="${5:-}"
  local threads=$(( conns < 2 ? 1 : 2 ))
  local output
  output=$(WRK_MOVE_INCLUDE="$include" wrk -t"$threads" -c"$conns" -d"${seconds}s" --timeout 2s \
             -s "$ROOT/bench/wrk/$script" "$BASE" 2>&1)
  local line
  line=$(grep '^RESULT' <<<"$output" || true)
  if [ -z "$line" ]; then
    echo "load: wrk gave no result for $name at $conns connections:" >&2
    echo "$output" >&2
    return 1
  fi
  local -A r=()
  local kv
  for kv in ${line#RESULT }; do r[${kv%%=*}]="${kv#*=}"; done
  local errors=$(( r[errors_connect] + r[errors_read] + r[errors_write] + r[errors_timeout] + r[errors_status] ))
  local peak
  peak=$(awk -v k="$(mpseq_peak_rss_kib "$SERVER_PID")" 'BEGIN {printf "%.1f", k / 1024}')
  printf '%s %s %s %s %s %s %s %s\n' "$name" "$conns" "${r[rps]}" "${r[p50_ms]}" "${r[p99_ms]}" "$errors" \
    "$peak" "${r[requests]}" >>"$WORK/results"
  printf '  %-26s c=%-3s %10s req/s  p50 %8s ms  p99 %8s ms  errors %s  peak RSS %s MiB\n' \
    "$name" "$conns" "${r[rps]}" "${r[p50_ms]}" "${r[p99_ms]}" "$errors" "$peak"
}

: >"$WORK/results"
for conns in $connections; do
  run "GET /healthz" healthz.lua "$conns" "$duration"
  run "POST /v1/tictactoe/move" tictactoe_move.lua "$conns" "$duration"
  run "POST /v1/tictactoe/move[terminals,weights]" tictactoe_move.lua "$conns" "$duration" "$LEAN_INCLUDE"
  run "GET /move_answer.json" static_answer.lua "$conns" "$duration"
  run "POST /v1/sequences" sequence_inline.lua "$conns" "$duration"
done

# --- Soak: memory over time ----------------------------------------------------------------------
soak_flat="skipped"
if [ "$soak" -gt 0 ]; then
  echo "load: soak, POST /v1/tictactoe/move and POST /v1/sequences at 32 connections for ${soak}s, RSS every second"
  : >"$WORK/rss"
  wrk -t1 -c16 -d"${soak}s" --timeout 2s -s "$ROOT/bench/wrk/tictactoe_move.lua" "$BASE" >"$WORK/soak_move.out" 2>&1 &
  move_pid=$!
  wrk -t1 -c16 -d"${soak}s" --timeout 2s -s "$ROOT/bench/wrk/sequence_inline.lua" "$BASE" >"$WORK/soak_seq.out" 2>&1 &
  seq_pid=$!
  while kill -0 "$move_pid" 2>/dev/null || kill -0 "$seq_pid" 2>/dev/null; do
    mpseq_rss_kib "$SERVER_PID" >>"$WORK/rss"
    sleep 1
  done
  wait "$move_pid" "$seq_pid" || true
  grep -h '^RESULT' "$WORK/soak_move.out" "$WORK/soak_seq.out" | sed 's/^/  soak /'
  # Flat: the mean RSS of the last quarter within 10 % (or 16 MiB) of the second quarter's — the first
  # quarter is warm-up (allocator arenas, caches, the sequence result store filling).
  soak_flat=$(awk '{v[NR] = $1} END {
      n = NR; q = int(n / 4); if (q < 1) { print "too-short"; exit }
      for (i = q + 1; i <= 2 * q; i++) a += v[i]; a /= q
      for (i = n - q + 1; i <= n; i++) b += v[i]; b /= q
      growth = b - a
      printf "%s second-quarter %.1f MiB, last-quarter %.1f MiB, growth %.1f MiB\n",
             (growth <= 0.10 * a || growth <= 16384) ? "flat" : "GROWING", a / 1024, b / 1024, growth / 1024
    }' "$WORK/rss")
  echo "  soak RSS: $soak_flat (samples: $(tr '\n' ' ' <"$WORK/rss" | awk '{printf "%s ... %s", $1, $NF}') KiB)"
  soak_errors=$(grep -h '^RESULT' "$WORK/soak_move.out" "$WORK/soak_seq.out" |
                sed 's/.*errors_connect=\([0-9]*\) errors_read=\([0-9]*\) errors_write=\([0-9]*\) errors_timeout=\([0-9]*\) errors_status=\([0-9]*\)/\1 \2 \3 \4 \5/' |
                awk '{s += $1 + $2 + $3 + $4 + $5} END {print s + 0}')
  echo "  soak errors: $soak_errors"
fi

# --- Targets (issue 7) ---------------------------------------------------------------------------
verdict=0
health32=$(awk '$2 == "/healthz" && $3 == 32 {print $4}' "$WORK/results")
read -r move32 move_p99 move_err < <(awk '$2 == "/v1/tictactoe/move" && $3 == 32 {print $4, $6, $7}' "$WORK/results") || true
read -r lean32 lean_p99 lean_err < <(awk '$2 == "/v1/tictactoe/move[terminals,weights]" && $3 == 32 {print $4, $6, $7}' "$WORK/results") || true
static32=$(awk '$2 == "/move_answer.json" && $3 == 32 {print $4}' "$WORK/results")
if [ -n "${health32:-}" ] && [ -n "${move32:-}" ]; then
  echo "load: targets at 32 connections"
  check() { if awk "BEGIN {exit !($2)}"; then echo "  PASS $1"; else echo "  MISS $1"; verdict=1; fi; }
  check "move throughput $move32 req/s >= half of /healthz $health32 req/s" "$move32 >= 0.5 * $health32"
  check "move p99 $move_p99 ms <= 10 ms" "$move_p99 <= 10"
  check "move errors $move_err == 0" "$move_err == 0"
  if [ -n "${lean32:-}" ]; then  # issue 18: the lean move
    check "lean move throughput $lean32 req/s >= half of /healthz $health32 req/s" "$lean32 >= 0.5 * $health32"
    check "lean move p99 $lean_p99 ms <= 10 ms" "$lean_p99 <= 10"
    check "lean move errors $lean_err == 0" "$lean_err == 0"
  fi
  # Not a target: what no implementation of the move can exceed here, since it must send these bytes.
  [ -n "${static32:-}" ] && awk -v s="$static32" -v h="$health32" -v m="$move32" 'BEGIN {
      printf "  ceiling: a move'"'"'s answer as a static file %.1f req/s = %.0f %% of /healthz; the move reaches %.0f %% of it\n",
             s, 100 * s / h, 100 * m / s }'
  [ "$soak" -gt 0 ] && check "memory flat over ${soak}s soak (${soak_flat%% *})" "\"${soak_flat%% *}\" == \"flat\""
fi
echo "load: server peak RSS $(awk -v k="$(mpseq_peak_rss_kib "$SERVER_PID")" 'BEGIN {printf "%.1f", k / 1024}') MiB"

if [ -n "$out" ]; then
  {
    echo "| endpoint | connections | requests/s | p50 ms | p99 ms | errors | peak RSS MiB |"
    echo "|---|---|---|---|---|---|---|"
    awk '{name = $1 " " $2; printf "| %s | %s | %s | %s | %s | %s | %s |\n", name, $3, $4, $5, $6, $7, $8}' "$WORK/results"
    [ "$soak" -gt 0 ] && echo "" && echo "Soak ${soak}s: $soak_flat; errors $soak_errors"
  } >"$out"
  echo "load: table written to $out"
fi
[ "$strict" -eq 1 ] && exit "$verdict"
exit 0
