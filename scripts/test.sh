#!/usr/bin/env bash
# Sets up (Debian packages, build) and runs every test: the ctest suites (unit, e2e over loopback,
# the web UI in headless Chromium), then every quality gate of scripts/quality.sh: the format of the
# changed files, the whole suite under ASan+UBSan and the concurrency tests under TSan, every fuzz
# target briefly on its corpus, two replicas behind Debian's nginx, kill -9 / full and read-only
# data directory / a 60 s soak, the Docker image's runtime packages. `.ci/run` calls exactly this.
# Every stage runs even after one fails; the closing lines name each failed test, the stage it ran
# in and the file of its full output (all under build/test-logs/, scripts/lib/test_logs.sh).
# Usage: scripts/test.sh [--quick | quality.sh options]   (--quick: the ctest suites only;
#        e.g. scripts/test.sh --skip fuzz,docker passes --skip to scripts/quality.sh)
# Environment: MPSEQ_CTEST_ARGS, more ctest arguments for the ctest stage (-R REGEX reruns a few).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/test_logs.sh
test_logs_reset
scripts/setup.sh build
tests/browser/setup.sh  # chromium and playwright-core for the browser_ui test
status=0
# shellcheck disable=SC2086  # MPSEQ_CTEST_ARGS is a list of arguments
run_stage ctest ctest_stage ctest build -j"$(nproc)" --timeout 600 ${MPSEQ_CTEST_ARGS:-} || status=1
if [ "${1:-}" != "--quick" ]; then
  MPSEQ_TEST_LOGS_KEEP=1 scripts/quality.sh "$@" || status=1
fi
test_logs_summary || status=1
exit "$status"
