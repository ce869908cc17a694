#!/usr/bin/env bash
# The quality gates, for CI (.ci/run through scripts/test.sh) and for anyone before a release:
#   format  scripts/check_format.sh   clang-format on the C++ files changed since the base
#   asan    scripts/sanitize.sh asan  ASan+UBSan on the whole ctest suite
#   tsan    scripts/sanitize.sh tsan  TSan on the `concurrency` tests
#   fuzz    tests/fuzz/run.sh 20      every libFuzzer target briefly on its committed corpus
#   nginx   tests/nginx/run.sh        two replicas behind Debian's nginx with docker/nginx.conf
#   faults  tests/faults/run.sh       kill -9 during uploads, full and read-only data dir, 60 s soak
#   docker  docker/check_runtime_deps.sh   the image's runtime packages cover what mpseq links
# About 15 minutes on 2 cores with a warm ccache. Each gate's output is kept in
# build/test-logs/<gate>.log; run alone, it ends with the summary of scripts/lib/test_logs.sh (each
# failed test, its gate and the file of its output) and "quality: N passed, N failed".
# Usage: scripts/quality.sh [--fuzz-seconds S=20] [--soak-seconds S=60] [--skip asan,fuzz,...]
#        (--skip sanitize skips asan and tsan)
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
source scripts/lib/test_logs.sh
[ -n "${MPSEQ_TEST_LOGS_KEEP:-}" ] || test_logs_reset
fuzz_seconds=20
soak_seconds=60
skip=""
while [ $# -gt 0 ]; do
  case "$1" in
    --fuzz-seconds) fuzz_seconds="$2"; shift 2 ;;
    --soak-seconds) soak_seconds="$2"; shift 2 ;;
    --skip) skip="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done

# What the gates need beyond scripts/setup.sh's packages.
PACKAGES=(clang nginx sqlite3 jq curl python3)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ] && ! { [ "${missing[*]}" = python3 ] && command -v python3 >/dev/null; }; then
  echo "quality: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
scripts/setup.sh build >/dev/null || { echo "quality: the release build failed"; exit 1; }
export MPSEQ_BIN="$ROOT/build/mpseq"

passed=0
failed=0
gate() {  # gate NAME COMMAND...
  local name="$1"; shift
  if [[ ",$skip," == *",$name,"* ]] || { [[ ",$skip," == *",sanitize,"* ]] && [[ "$name" == ?san ]]; }; then
    test_logs_record "$name" skipped 0
    return
  fi
  echo "=== quality: $name"
  if run_stage "$name" "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
}
gate format scripts/check_format.sh
gate asan scripts/sanitize.sh asan
gate tsan scripts/sanitize.sh tsan
gate fuzz tests/fuzz/run.sh "$fuzz_seconds" --jobs 2
gate nginx tests/nginx/run.sh
gate faults tests/faults/run.sh "$soak_seconds"
gate docker docker/check_runtime_deps.sh "$MPSEQ_BIN"

[ -n "${MPSEQ_TEST_LOGS_KEEP:-}" ] || test_logs_summary || true
echo "quality: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
