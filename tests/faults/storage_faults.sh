#!/usr/bin/env bash
# Storage faults: a full data directory and a read-only one. mpseq must answer a clear error
# (problem+json naming the cause, a 5xx: it is not the client's fault), keep serving everything
# already stored, lose nothing it acknowledged, leave SQLite's integrity check passing, and recover
# once space or write access comes back.
#
# The data directory is a small tmpfs (`mount -t tmpfs -o size=…`), remounted read-only or larger
# while the server runs: that needs root with CAP_SYS_ADMIN (CI's machine has it). Without it the
# read-only case falls back to running the server as `nobody` on a directory it may not write
# (the full case has no unprivileged equivalent and is skipped, said so in the output).
set -uo pipefail
source "$(dirname "$0")/common.sh"
command -v sqlite3 >/dev/null || { echo "storage: needs sqlite3 (apt-get install sqlite3)"; exit 1; }
BIN="$(mpseq_binary "$ROOT")" || exit 1
WORK="$(mktemp -d /tmp/mpseq-storage.XXXXXX)"
MNT="$WORK/mnt"
mkdir -p "$MNT"
cleanup() { mpseq_stop_all; mountpoint -q "$MNT" && umount "$MNT"; rm -rf "$WORK"; }
trap cleanup EXIT

can_mount=0
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=2m,mode=0755 mpseq-faults "$MNT" 2>/dev/null; then can_mount=1; fi

problem_of() {  # the last upload's answer: "STATUS CONTENT-TYPE DETAIL"
  curl -s -m 10 -D "$WORK/headers" -o "$WORK/body" -H 'Content-Type: application/json' \
       --data-binary "$1" -w '%{http_code}' "$BASE/v1/grammars"
  echo " $(tr -d '\r' <"$WORK/headers" | awk -F': ' 'tolower($1) == "content-type" {print $2}')" \
       "$(jq -r '(.detail // "") + " " + (.title // "")' "$WORK/body" 2>/dev/null)"
}

if [ "$can_mount" -eq 1 ]; then
  echo "storage: data directory on a 2 MiB tmpfs at $MNT"
  DATA="$MNT/data"
  mpseq_start S "$BIN" "$DATA" "$WORK/full.log" || exit 1
  BASE="http://127.0.0.1:$S_PORT"
  # --- Full -------------------------------------------------------------------------------------
  : >"$WORK/acked"
  last=""
  for i in $(seq 1 400); do
    read -r code id < <(upload grammars "$(grammar_body "full$i" 400)")
    if [ -n "$id" ]; then echo "$id" >>"$WORK/acked"; else last="$code"; break; fi
  done
  acked=$(wc -l <"$WORK/acked")
  echo "storage: $acked uploads acknowledged before the disk filled (then $last)"
  check "full: the disk filled before 400 uploads" test -n "$last"
  answer="$(problem_of "$(grammar_body "fullagain" 400)")"
  check "full: a clear error (5xx problem+json naming the full disk): $answer" \
    matches "$answer" '^(500|503|507) application/problem\+json.*(full|space|disk)'
  check "full: /healthz still answers" equals "$(curl -s -o /dev/null -w '%{http_code}' "$BASE/healthz")" 200
  missing=0
  while read -r id; do
    [ "$(curl -s "$BASE/v1/grammars/$id" | jq -r '.id // empty')" = "$id" ] || missing=$((missing + 1))
  done <"$WORK/acked"
  check "full: all $acked acknowledged uploads still readable" equals "$missing" 0
  check "full: the refused upload is not listed" equals \
    "$(curl -s -o /dev/null -w '%{http_code}' "$BASE/v1/grammars/fullagain")" 404
  # Space comes back: uploads work again without a restart.
  mount -o remount,size=16m "$MNT"
  read -r code id < <(upload grammars "$(grammar_body "afterfull" 400)")
  check "full: after space is freed an upload succeeds ($code)" test -n "$id"
  mpseq_stop "$S_PID"
  check "full: integrity after shutdown" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
  mpseq_start S "$BIN" "$DATA" "$WORK/full-restart.log" || exit 1
  BASE="http://127.0.0.1:$S_PORT"
  missing=0
  while read -r id; do
    [ "$(curl -s "$BASE/v1/grammars/$id" | jq -r '.id // empty')" = "$id" ] || missing=$((missing + 1))
  done <"$WORK/acked"
  check "full: all acknowledged uploads present after restart" equals "$missing" 0

  # --- Read-only while running ------------------------------------------------------------------
  read -r code before < <(upload grammars "$(grammar_body "beforero" 3)")
  mount -o remount,ro "$MNT"
  answer="$(problem_of "$(grammar_body "duringro" 3)")"
  check "read-only: a clear error (5xx problem+json naming it): $answer" \
    matches "$answer" '^(500|503|507) application/problem\+json.*(read.?only|readonly|write|permission)'
  check "read-only: reads still served" equals "$(curl -s "$BASE/v1/grammars/$before" | jq -r '.id // empty')" "$before"
  check "read-only: /healthz still answers" equals "$(curl -s -o /dev/null -w '%{http_code}' "$BASE/healthz")" 200
  mount -o remount,rw "$MNT"
  read -r code id < <(upload grammars "$(grammar_body "afterro" 3)")
  check "read-only: writable again, an upload succeeds ($code)" test -n "$id"
  mpseq_stop "$S_PID"
  check "read-only: integrity after shutdown" equals "$(integrity "$DATA/mpseq.sqlite3")" ok

  # --- Read-only from the start -----------------------------------------------------------------
  mount -o remount,ro "$MNT"
  "$BIN" serve --host 127.0.0.1 --port 0 --data-dir "$DATA" >"$WORK/ro-start.log" 2>&1 &
  pid=$!
  MPSEQ_STARTED_PIDS+=("$pid")
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    # Serving read-only is acceptable too, if reads work and writes say why they fail.
    port=$(grep -m1 '"msg":"ready"' "$WORK/ro-start.log" | grep -o '"port":[0-9]*' | cut -d: -f2)
    BASE="http://127.0.0.1:$port"
    answer="$(problem_of "$(grammar_body "rostart" 3)")"
    check "read-only at start: serves, and a write says why it fails: $answer" \
      matches "$answer" '^(500|503|507) application/problem\+json'
    mpseq_stop "$pid"
  else
    wait "$pid"; rc=$?
    check "read-only at start: exits non-zero ($rc)" test "$rc" -ne 0
    check "read-only at start: the log names the data directory" \
      matches "$(cat "$WORK/ro-start.log")" 'read.?only|readonly|not writable|cannot'
  fi
  mount -o remount,rw "$MNT"
  check "read-only at start: the store is intact" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
else
  echo "storage: cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN): the full-disk case is skipped"
  if command -v setpriv >/dev/null && [ "$(id -u)" -eq 0 ]; then
    DATA="$WORK/rodata"
    mkdir -p "$DATA"
    "$BIN" serve --host 127.0.0.1 --port 0 --data-dir "$WORK/seed" >"$WORK/seed.log" 2>&1 &
    seed_pid=$!; MPSEQ_STARTED_PIDS+=("$seed_pid"); sleep 2; mpseq_stop "$seed_pid"
    cp -a "$WORK/seed/." "$DATA/" && chmod -R a+rX,a-w "$DATA"
    setpriv --reuid=nobody --regid=nogroup --clear-groups "$BIN" serve --host 127.0.0.1 --port 0 \
      --data-dir "$DATA" >"$WORK/ro-start.log" 2>&1 &
    pid=$!; MPSEQ_STARTED_PIDS+=("$pid")
    for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then mpseq_stop "$pid"; rc=0; else wait "$pid"; rc=$?; fi
    check "read-only (as nobody): a clear refusal to start ($rc)" \
      matches "$rc $(cat "$WORK/ro-start.log")" '^[1-9].*(read.?only|readonly|not writable|cannot)'
    chmod -R u+w "$DATA"
    check "read-only (as nobody): the store is intact" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
  fi
fi
finish "storage"
