#!/usr/bin/env bash
# The cost of the shared store under load (issue 19): the tic-tac-toe move through Debian's nginx
# (docker/nginx.conf) with two replicas on one PostgreSQL, against one replica on SQLite at the same
# load on the same machine (each replica with the default --threads, its cores: a thread that waits
# on the database leaves the core to the other replica's). Every move looks
# up the stored grammar and library by name, which on PostgreSQL is a query each. Prints requests/s,
# requests/s per core, p50/p99 and errors for both, and the p99 ratio (the issue asks <= 1.5).
# PostgreSQL 15 runs from a temporary directory as the `postgres` user (as root), with its
# default durability, and is removed on exit, like everything else started here.
# Usage: bench/replicas_load.sh [--duration S=20] [--connections N=16]   (REPLICA_THREADS: --threads of
#        each PostgreSQL replica, default the cores)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
source "$ROOT/scripts/lib/mpseq_serve.sh"

duration=20
conns=16
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --connections) conns="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
for tool in wrk curl nginx; do
  command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] || { echo "needs $tool (apt-get install $tool)" >&2; exit 2; }
done
PGBIN="$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -1)"
[ -x "$PGBIN/postgres" ] || { echo "needs Debian's postgresql (scripts/setup.sh installs it)" >&2; exit 2; }
NGINX="$(command -v nginx || echo /usr/sbin/nginx)"
BIN="$(mpseq_binary "$ROOT")" || exit 1
cores=$(nproc)
WORK="$(mktemp -d /tmp/mpseq-replicas-load.XXXXXX)"
chmod 711 "$WORK"  # the postgres user reaches its directory inside
NGINX_PID=""
PG_PID=""
as_pg=()
[ "$(id -u)" -eq 0 ] && as_pg=(runuser -u postgres --)
cleanup() {
  [ -n "$NGINX_PID" ] && kill -QUIT "$NGINX_PID" 2>/dev/null && wait "$NGINX_PID" 2>/dev/null
  mpseq_stop_all
  [ -n "$PG_PID" ] && kill -INT "$PG_PID" 2>/dev/null && wait "$PG_PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT

# --- PostgreSQL ----------------------------------------------------------------------------------
mkdir -p "$WORK/pg"
[ "$(id -u)" -eq 0 ] && chown postgres "$WORK/pg"
"${as_pg[@]}" "$PGBIN/initdb" -D "$WORK/pg/data" -A trust -U mpseq -E UTF8 --locale=C >"$WORK/initdb.log"
"${as_pg[@]}" "$PGBIN/postgres" -D "$WORK/pg/data" -k "$WORK/pg" -c listen_addresses= >"$WORK/pg.log" 2>&1 &
PG_PID=$!
for _ in $(seq 1 100); do "$PGBIN/pg_isready" -q -h "$WORK/pg" -U mpseq && break; sleep 0.1; done
psql -X -q -h "$WORK/pg" -U mpseq -d postgres -c "CREATE DATABASE mpseq"
STORE="postgresql://mpseq@/mpseq?host=$WORK/pg"

# --- nginx in front of the given ports -------------------------------------------------------------
start_nginx() {
  [ -n "$NGINX_PID" ] && kill -QUIT "$NGINX_PID" 2>/dev/null && wait "$NGINX_PID" 2>/dev/null
  mkdir -p "$WORK/nginx"
  cp "$ROOT/docker/nginx.conf" "$WORK/nginx/nginx.conf"
  PROXY_PORT="$(mpseq_free_port)"
  echo "listen 127.0.0.1:$PROXY_PORT;" >"$WORK/nginx/mpseq-listen.conf"
  : >"$WORK/nginx/mpseq-upstreams.conf"
  for port in "$@"; do echo "server 127.0.0.1:$port max_fails=2 fail_timeout=5s;" >>"$WORK/nginx/mpseq-upstreams.conf"; done
  "$NGINX" -p "$WORK/nginx" -c "$WORK/nginx/nginx.conf" -g "daemon off; pid $WORK/nginx/nginx.pid;" \
    >/dev/null 2>"$WORK/nginx-error.log" &
  NGINX_PID=$!
  for _ in $(seq 1 50); do curl -sf -o /dev/null "http://127.0.0.1:$PROXY_PORT/nginx-healthz" && break; sleep 0.1; done
}

# run NAME: wrk on the move through the proxy; prints and records the figures.
run() {
  local name="$1"
  local base="http://127.0.0.1:$PROXY_PORT"
  # Warm-up: every replica parses the example and fills its caches before the measured run.
  WRK_BOARDS="X........,....X....,X...O...X" WRK_SCRIPT_DIR="$ROOT/bench/wrk" \
    wrk -t2 -c"$conns" -d3s --timeout 2s -s "$ROOT/bench/wrk/tictactoe_move.lua" "$base" >/dev/null 2>&1
  local line
  line=$(WRK_BOARDS="X........,....X....,X...O...X" WRK_SCRIPT_DIR="$ROOT/bench/wrk" \
    wrk -t2 -c"$conns" -d"${duration}s" --timeout 2s -s "$ROOT/bench/wrk/tictactoe_move.lua" "$base" 2>&1 |
    grep '^RESULT')
  local -A r=()
  local kv
  for kv in ${line#RESULT }; do r[${kv%%=*}]="${kv#*=}"; done
  local errors=$(( r[errors_connect] + r[errors_read] + r[errors_write] + r[errors_timeout] + r[errors_status] ))
  local per_core
  per_core=$(awk -v x="${r[rps]}" -v c="$cores" 'BEGIN {printf "%.1f", x / c}')
  printf '  %-34s c=%-3s %8s req/s  %7s req/s/core  p50 %7s ms  p99 %7s ms  errors %s\n' \
    "$name" "$conns" "${r[rps]}" "$per_core" "${r[p50_ms]}" "${r[p99_ms]}" "$errors"
  printf '%s\n' "${r[p99_ms]}" >"$WORK/p99-$2"
}

echo "replicas load: $(nproc) cores, $duration s at $conns connections, wrk $(wrk -v 2>&1 | head -1 | awk '{print $2}'), $("$PGBIN/postgres" --version)"
per_replica="${REPLICA_THREADS:-$cores}"

mpseq_start S "$BIN" "$WORK/sqlite" "$WORK/s.log" --preload "$ROOT/examples/tictactoe" --threads "$cores"
start_nginx "$S_PORT"
run "1 replica, SQLite (--threads $cores)" sqlite
mpseq_stop "$S_PID"

mpseq_start A "$BIN" "$WORK/a" "$WORK/a.log" --store "$STORE" --preload "$ROOT/examples/tictactoe" --threads "$per_replica"
mpseq_start B "$BIN" "$WORK/b" "$WORK/b.log" --store "$STORE" --preload "$ROOT/examples/tictactoe" --threads "$per_replica"
start_nginx "$A_PORT" "$B_PORT"
run "2 replicas, PostgreSQL (--threads $per_replica each)" postgres
curl -s "http://127.0.0.1:$A_PORT/metrics" | awk '
  /^mpseq_store_query_duration_seconds_count/ {n = $2} /^mpseq_store_query_duration_seconds_sum/ {s = $2}
  END {printf "  replica A ran %d statements on PostgreSQL, %.3f ms each on average\n", n, 1000 * s / n}'
awk -v s="$(cat "$WORK/p99-sqlite")" -v p="$(cat "$WORK/p99-postgres")" \
  'BEGIN {printf "  p99 PostgreSQL / SQLite = %.2f (the issue asks <= 1.5)\n", p / s}'
