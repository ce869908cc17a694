#!/usr/bin/env bash
# The quality gates of issue 7, for CI (.ci/run) and for anyone before a release:
#   1. scripts/sanitize.sh      ASan+UBSan on the whole ctest suite, TSan on the `concurrency` tests
#   2. tests/fuzz/run.sh 20     every libFuzzer target briefly on its committed corpus
#   3. tests/nginx/run.sh       two replicas behind Debian's nginx with docker/nginx.conf
#   4. tests/faults/run.sh      kill -9 during uploads, full and read-only data dir, 60 s soak
#   5. docker/check_runtime_deps.sh   the image's runtime packages cover what mpseq links
# About 15 minutes on 2 cores with a warm ccache. Ends with "quality: N passed, N failed".
# Usage: scripts/quality.sh [--fuzz-seconds S=20] [--soak-seconds S=60] [--skip sanitize,fuzz,...]
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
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
results=()
gate() {  # gate NAME COMMAND...
  local name="$1"; shift
  if [[ ",$skip," == *",$name,"* ]]; then results+=("skipped  $name"); return; fi
  echo "=== quality: $name"
  local start=$SECONDS
  if "$@"; then
    passed=$((passed + 1)); results+=("passed   $name ($((SECONDS - start)) s)")
  else
    failed=$((failed + 1)); results+=("FAILED   $name ($((SECONDS - start)) s)")
  fi
}
gate sanitize scripts/sanitize.sh all
gate fuzz tests/fuzz/run.sh "$fuzz_seconds" --jobs 2
gate nginx tests/nginx/run.sh
gate faults tests/faults/run.sh "$soak_seconds"
gate docker docker/check_runtime_deps.sh "$MPSEQ_BIN"

echo "=== quality: summary"
printf '  %s\n' "${results[@]}"
echo "quality: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
