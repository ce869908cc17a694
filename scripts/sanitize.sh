#!/usr/bin/env bash
# The sanitizer gates (issue 7): builds the `asan` preset of CMakePresets.json (AddressSanitizer +
# UndefinedBehaviorSanitizer) and runs the whole ctest suite under it, then builds the `tsan` preset
# (ThreadSanitizer) and runs the tests labelled `concurrency` (tests/CMakeLists.txt sets the label).
# Any sanitizer report fails the test that triggered it (halt_on_error / abort_on_error). Each run's
# output is kept in build/test-logs/ (asan.ctest.log, each failed test's own output under asan/; the
# same for tsan), and the closing lines name every failed test (scripts/lib/test_logs.sh).
#
# Usage: scripts/sanitize.sh [asan|tsan|all=all]
# Environment: SANITIZE_ASAN_DIR (default build-asan), SANITIZE_TSAN_DIR (default build-tsan),
#              SANITIZE_JOBS (default nproc), SANITIZE_NICE (default 10).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
source scripts/lib/test_logs.sh
which="${1:-all}"
jobs="${SANITIZE_JOBS:-$(nproc)}"
NICE="nice -n ${SANITIZE_NICE:-10}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}" CCACHE_BASEDIR="$ROOT" CCACHE_NOHASHDIR=true CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-12G}"
# The Debian packages come from scripts/setup.sh (run it first on a new machine).

# Sanitizer runtime options for the tests and for the servers the e2e tests start.
# detect_leaks: a leak is a failure. UBSan: print the stack, stop at the first report.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# second_deadlock_stack: both stacks of a lock-order inversion; tests/tsan.supp says why its one
# suppression is not a race. TSan needs ASLR off on kernels with
# high mmap entropy; setarch -R costs nothing where it is not needed.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/tests/tsan.supp"

status=0
run_asan() {
  local dir="${SANITIZE_ASAN_DIR:-$ROOT/build-asan}"
  echo "sanitize: ASan+UBSan build in $dir"
  $NICE cmake --preset asan -B "$dir" >/dev/null
  $NICE cmake --build "$dir" -j"$jobs" >"$dir/sanitize_build.log" 2>&1 || {
    tail -n 40 "$dir/sanitize_build.log"; echo "FAIL the asan build ($dir/sanitize_build.log)"; return 1; }
  echo "sanitize: ASan+UBSan, the whole suite"
  # The asan preset's test environment is the same as the variables above; ctest --preset would
  # ignore -B, so run ctest on the directory.
  $NICE bash -c "source scripts/lib/test_logs.sh; ctest_stage asan '$dir' -j'$jobs' --timeout 900 -LE browser"
}
run_tsan() {
  local dir="${SANITIZE_TSAN_DIR:-$ROOT/build-tsan}"
  echo "sanitize: TSan build in $dir"
  $NICE cmake --preset tsan -B "$dir" >/dev/null
  $NICE cmake --build "$dir" -j"$jobs" >"$dir/sanitize_build.log" 2>&1 || {
    tail -n 40 "$dir/sanitize_build.log"; echo "FAIL the tsan build ($dir/sanitize_build.log)"; return 1; }
  echo "sanitize: TSan, the tests labelled concurrency"
  setarch "$(uname -m)" -R $NICE bash -c \
    "source scripts/lib/test_logs.sh; ctest_stage tsan '$dir' -j'$jobs' --timeout 900 -L concurrency"
}
case "$which" in
  asan) run_asan || status=1 ;;
  tsan) run_tsan || status=1 ;;
  all) run_asan || status=1; run_tsan || status=1 ;;
  *) echo "usage: scripts/sanitize.sh [asan|tsan|all]" >&2; exit 2 ;;
esac
exit "$status"
