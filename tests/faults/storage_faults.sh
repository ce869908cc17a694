#!/usr/bin/env bash
# Storage faults: a full data directory and a read-only one. mpseq must answer a clear error
# (problem+json naming the cause, a 5xx: it is not the client's fault), keep serving everything
# already stored, lose nothing it acknowledged, leave SQLite's integrity check passing, and recover
# once space or write access comes back.
#
# The data directory is a small tmpfs (`mount -t tmpfs -o size=…`), remounted larger while the
# server runs and read-only between runs: that needs root with CAP_SYS_ADMIN (CI's machine has it).
# Linux refuses to remount a filesystem read-only while a process has a file on it open for writing
# ("mount point is busy": mpseq keeps the SQLite store and its lock open), so a data directory
# cannot turn read-only under a running server; the read-only case is a server started on one.
# Acceptable there: refusing to start, non-zero with a message naming the cause, or serving reads
# while every write answers a 5xx problem+json naming it. Never a hang. Without CAP_SYS_ADMIN the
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

# start_readonly LABEL DATA_DIR KNOWN_ID [runner...]: starts mpseq (through the runner, e.g. setpriv)
# on a data directory it cannot write and checks one of the acceptable outcomes (see the top).
# KNOWN_ID, when not empty, is a grammar already in the store that must stay readable if it serves.
start_readonly() {
  local label="$1" data="$2" known="$3"; shift 3
  local log="$WORK/ro-$label.log" pid rc port="" waited
  "$@" "$BIN" serve --host 127.0.0.1 --port 0 --data-dir "$data" >"$log" 2>&1 &
  pid=$!
  MPSEQ_STARTED_PIDS+=("$pid")
  for waited in $(seq 1 300); do  # 30 s: ready, or gone
    port=$(grep -m1 '"msg":"ready"' "$log" | grep -o '"port":[0-9]*' | cut -d: -f2)
    [ -n "$port" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if [ -n "$port" ]; then
    BASE="http://127.0.0.1:$port"
    local answer
    answer="$(problem_of "$(grammar_body "ro$label" 3)")"
    check "$label: serves, and a write says why it fails: $answer" \
      matches "$answer" '^(500|503|507) application/problem\+json.*(read.?only|readonly|write|permission)'
    [ -z "$known" ] || check "$label: serves, and reads what is stored" \
      equals "$(curl -s "$BASE/v1/grammars/$known" | jq -r '.id // empty')" "$known"
    check "$label: serves, and /healthz answers" equals "$(curl -s -o /dev/null -w '%{http_code}' "$BASE/healthz")" 200
    mpseq_stop "$pid"
  elif kill -0 "$pid" 2>/dev/null; then
    check "$label: neither ready nor exited after 30 s (a hang); its log: $(tail -n 3 "$log")" false
    mpseq_stop "$pid" KILL
  else
    wait "$pid"; rc=$?
    check "$label: refuses to start, exit status non-zero ($rc)" test "$rc" -ne 0
    check "$label: the error names the cause: $(grep -m1 '"level":"critical"' "$log")" \
      matches "$(grep '"level":"critical"' "$log")" 'read.?only|readonly|not writable|permission denied'
  fi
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

  # --- Read-only ----------------------------------------------------------------------------------
  read -r code before < <(upload grammars "$(grammar_body "beforero" 3)")
  check "read-only: an upload before ($code)" test -n "$before"
  mpseq_stop "$S_PID"
  check "read-only: integrity before" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
  mount -o remount,ro "$MNT"
  check "read-only: the tmpfs is remounted read-only" matches "$(findmnt -no OPTIONS "$MNT")" '(^|,)ro(,|$)'
  start_readonly "read-only store" "$DATA" "$before"
  # A data directory that does not exist yet and cannot be created.
  start_readonly "read-only, no data directory" "$MNT/absent" ""
  check "read-only: the store is intact" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
  mount -o remount,rw "$MNT"
  mpseq_start S "$BIN" "$DATA" "$WORK/ro-restart.log" || exit 1
  BASE="http://127.0.0.1:$S_PORT"
  check "read-only: writable again, what was stored is there" \
    equals "$(curl -s "$BASE/v1/grammars/$before" | jq -r '.id // empty')" "$before"
  read -r code id < <(upload grammars "$(grammar_body "afterro" 3)")
  check "read-only: writable again, an upload succeeds ($code)" test -n "$id"
  mpseq_stop "$S_PID"
  check "read-only: integrity after shutdown" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
else
  echo "storage: cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN): the full-disk case is skipped"
  if command -v setpriv >/dev/null && [ "$(id -u)" -eq 0 ]; then
    DATA="$WORK/rodata"
    mkdir -p "$DATA"
    chmod a+x "$WORK"  # nobody may reach the directory, not write it
    "$BIN" serve --host 127.0.0.1 --port 0 --data-dir "$WORK/seed" >"$WORK/seed.log" 2>&1 &
    seed_pid=$!; MPSEQ_STARTED_PIDS+=("$seed_pid"); sleep 2; mpseq_stop "$seed_pid"
    cp -a "$WORK/seed/." "$DATA/" && chmod -R a+rX,a-w "$DATA"
    start_readonly "read-only (as nobody)" "$DATA" "" setpriv --reuid=nobody --regid=nogroup --clear-groups
    chmod -R u+w "$DATA"
    check "read-only (as nobody): the store is intact" equals "$(integrity "$DATA/mpseq.sqlite3")" ok
  fi
fi
finish "storage"
