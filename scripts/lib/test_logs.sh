# shellcheck shell=bash
# Shell helpers (sourced) that keep every stage's output on disk and say at the end what failed:
# scripts/test.sh, scripts/quality.sh and scripts/sanitize.sh. Each stage writes its whole output to
# $MPSEQ_TEST_LOGS/<stage>.log and one line per failed test to $MPSEQ_TEST_LOGS/<stage>.failed
# ("<test><TAB><file with its full output>"); test_logs_summary prints them all, so the closing lines
# of a red run name every failed test, the stage it ran in and where its output is.

: "${MPSEQ_TEST_LOGS:=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/test-logs}"
export MPSEQ_TEST_LOGS

# test_logs_reset: a fresh, empty log directory (the outermost script calls it once).
test_logs_reset() {
  rm -rf "$MPSEQ_TEST_LOGS"
  mkdir -p "$MPSEQ_TEST_LOGS"
}

# test_logs_record STAGE STATUS|skipped SECONDS: one line of the closing summary.
test_logs_record() {
  mkdir -p "$MPSEQ_TEST_LOGS"
  local word
  case "$2" in
    0) word=passed ;;
    skipped) word=skipped ;;
    *) word=FAILED ;;
  esac
  printf '%s\t%s\t%s\n' "$1" "$word" "$3" >>"$MPSEQ_TEST_LOGS/stages.tsv"
}

# ctest_stage STAGE BUILD_DIR [ctest args...]: runs ctest with its whole output in STAGE.ctest.log
# and a JUnit report, then lists each failed test with a file of its own output (taken from the
# report; without python3, the ctest log stands in).
ctest_stage() {
  local stage="$1" dir="$2"
  shift 2
  mkdir -p "$MPSEQ_TEST_LOGS"
  local log="$MPSEQ_TEST_LOGS/$stage.ctest.log" junit="$MPSEQ_TEST_LOGS/$stage.junit.xml"
  {
    local rc=0
    ctest --test-dir "$dir" --output-on-failure --output-junit "$junit" "$@" || rc=$?
    echo "$rc" >"$log.rc"
  } 2>&1 | tee "$log"
  local status
  status="$(cat "$log.rc")"
  rm -f "$log.rc"
  : >"$MPSEQ_TEST_LOGS/$stage.failed"
  if [ "$status" -ne 0 ]; then
    if command -v python3 >/dev/null && [ -s "$junit" ]; then
      python3 - "$junit" "$MPSEQ_TEST_LOGS/$stage" >"$MPSEQ_TEST_LOGS/$stage.failed" <<'PY'
import os, re, sys
import xml.etree.ElementTree as ET
junit, out = sys.argv[1], sys.argv[2]
for case in ET.parse(junit).getroot().iter("testcase"):
    failed = case.find("failure") is not None or case.find("error") is not None
    if not failed and case.get("status") not in ("fail", "notrun"):
        continue
    name = case.get("name", "?")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, re.sub(r"[^A-Za-z0-9_.-]", "_", name) + ".log")
    with open(path, "w") as f:
        failure = case.find("failure")
        if failure is not None and failure.get("message"):
            f.write("ctest: " + failure.get("message") + "\n")
        f.write((case.findtext("system-out") or "") + "\n")
    print(name + "\t" + path)
PY
    fi
    # Without a report (ctest stopped early, or no python3): the names from ctest's own list.
    if [ ! -s "$MPSEQ_TEST_LOGS/$stage.failed" ] && [ -f "$dir/Testing/Temporary/LastTestsFailed.log" ]; then
      sed 's/^[0-9]*://' "$dir/Testing/Temporary/LastTestsFailed.log" |
        while read -r name; do printf '%s\t%s\n' "$name" "$log"; done >"$MPSEQ_TEST_LOGS/$stage.failed"
    fi
  fi
  return "$status"
}

# logged_stage STAGE COMMAND...: a stage that is not a ctest run; its output in STAGE.log, and each
# of its "FAIL <what>" lines (the convention of tests/nginx, tests/faults, tests/fuzz) listed.
logged_stage() {
  local stage="$1"
  shift
  mkdir -p "$MPSEQ_TEST_LOGS"
  local log="$MPSEQ_TEST_LOGS/$stage.log" status
  {
    local rc=0
    "$@" || rc=$?
    echo "$rc" >"$log.rc"
  } 2>&1 | tee "$log"
  status="$(cat "$log.rc")"
  rm -f "$log.rc"
  if [ "$status" -ne 0 ]; then
    grep -E '^FAIL ' "$log" | sed 's/^FAIL //' | while read -r what; do printf '%s\t%s\n' "$what" "$log"; done \
      >>"$MPSEQ_TEST_LOGS/$stage.failed"
  fi
  return "$status"
}

# run_stage STAGE COMMAND...: logged_stage, timed, with its line in the closing summary.
run_stage() {
  local stage="$1" start=$SECONDS status=0
  logged_stage "$@" || status=$?
  test_logs_record "$stage" "$status" $((SECONDS - start))
  return "$status"
}

# test_logs_summary: the closing lines. Returns 1 when any stage failed.
test_logs_summary() {
  local any=0 stage word seconds
  echo "=== summary (every stage's output is kept in $MPSEQ_TEST_LOGS/)"
  [ -f "$MPSEQ_TEST_LOGS/stages.tsv" ] || { echo "  no stage ran"; return 1; }
  while IFS=$'\t' read -r stage word seconds; do
    if [ "$word" = skipped ]; then
      printf '  %-7s %s\n' "$word" "$stage"
      continue
    fi
    printf '  %-7s %s (%s s)  %s\n' "$word" "$stage" "$seconds" "$MPSEQ_TEST_LOGS/$stage.log"
    [ "$word" = FAILED ] || continue
    any=1
    if [ -s "$MPSEQ_TEST_LOGS/$stage.failed" ]; then
      while IFS=$'\t' read -r name path; do
        printf '            failed in %s: %s  (%s)\n' "$stage" "$name" "$path"
      done <"$MPSEQ_TEST_LOGS/$stage.failed"
    else
      printf '            failed in %s before any test ran: see its log\n' "$stage"
    fi
  done <"$MPSEQ_TEST_LOGS/stages.tsv"
  return "$any"
}
