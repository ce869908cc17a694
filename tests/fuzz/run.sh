#!/usr/bin/env bash
# Builds the libFuzzer targets (clang++, ASan+UBSan, the `fuzz` preset's settings) and runs each on
# a scratch copy of its committed seed corpus for the given time. Crashes land in
# tests/fuzz/crashes/<target>/ (git-ignored); turn each into tests/fuzz/corpus/<target>/regress_* .
# Ends with a table of executions and coverage (libFuzzer's cov:) per target and "N passed, N failed".
#
# Usage: tests/fuzz/run.sh [seconds=60] [--jobs J=1] [--only REGEX] [--merge] [--no-build]
#   --merge   minimise what the run found into the committed corpus (libFuzzer -merge=1)
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_NICE (default 19).
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
seconds=60
jobs=1
only="."
merge=0
build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --merge) merge=1; shift ;;
    --no-build) build=0; shift ;;
    [0-9]*) seconds="$1"; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
BUILD="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
NICE="nice -n ${FUZZ_NICE:-19}"

if [ "$build" -eq 1 ]; then
  command -v clang++ >/dev/null || {
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang
  }
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}" CCACHE_BASEDIR="$ROOT" CCACHE_NOHASHDIR=true CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-12G}"
  $NICE cmake -S "$ROOT" -B "$BUILD" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DMPSEQ_BUILD_FUZZ=ON -DMPSEQ_BUILD_TESTS=OFF \
    -DMPSEQ_BUILD_BENCH=OFF -DMPSEQ_BUILD_SERVER=OFF >/dev/null || exit 1
  $NICE cmake --build "$BUILD" -j"$(nproc)" --target mpseq_fuzz >"$BUILD/fuzz_build.log" 2>&1 || {
    tail -n 40 "$BUILD/fuzz_build.log"; echo "fuzz: build failed"; exit 1; }
fi

dict_for() {
  case "$1" in
    fuzz_grammar_notation | fuzz_evaluation) echo "$ROOT/tests/fuzz/dict/notation.dict" ;;
    fuzz_nltk_import) echo "$ROOT/tests/fuzz/dict/nltk.dict" ;;
    *) echo "$ROOT/tests/fuzz/dict/json.dict" ;;
  esac
}

SCRATCH="$(mktemp -d /tmp/mpseq-fuzz.XXXXXX)"
trap 'rm -rf "$SCRATCH"' EXIT

# run_target NAME: one campaign; writes $SCRATCH/NAME.log and $SCRATCH/NAME.status
run_target() {
  local name="$1"
  local bin="$BUILD/fuzz/$name"
  local corpus="$ROOT/tests/fuzz/corpus/$name"
  local work="$SCRATCH/$name"
  local crashes="$ROOT/tests/fuzz/crashes/$name"
  mkdir -p "$work" "$crashes"
  [ -d "$corpus" ] && cp "$corpus"/* "$work"/ 2>/dev/null
  # -timeout: one input longer than 10 s is a hang; -rss_limit_mb: a leak or blow-up is a crash.
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    $NICE "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -dict="$(dict_for "$name")" -print_final_stats=1 -artifact_prefix="$crashes/" \
      "$work" >"$SCRATCH/$name.log" 2>&1
  echo $? >"$SCRATCH/$name.status"
  if [ "$merge" -eq 1 ] && [ -d "$corpus" ]; then
    $NICE "$bin" -merge=1 -max_len=8192 "$corpus" "$work" >>"$SCRATCH/$name.merge.log" 2>&1
  fi
}

targets=()
for bin in "$BUILD"/fuzz/fuzz_*; do
  [ -x "$bin" ] || continue
  name="$(basename "$bin")"
  [[ "$name" =~ $only ]] && targets+=("$name")
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz: no targets in $BUILD/fuzz"; exit 1; }
echo "fuzz: ${#targets[@]} targets, ${seconds}s each, $jobs at a time"

running=0
for name in "${targets[@]}"; do
  run_target "$name" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

passed=0
failed=0
printf '%-26s %12s %10s %8s %8s %8s  %s\n' target executions exec/s cov ft corpus result
for name in "${targets[@]}"; do
  log="$SCRATCH/$name.log"
  status="$(cat "$SCRATCH/$name.status" 2>/dev/null || echo 1)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)"
  last="$(grep -E '^#[0-9]+' "$log" | grep 'cov:' | tail -n 1)"
  cov="$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.*corp: \([0-9]*\).*/\1/p' <<<"$last")"
  if [ "$status" -eq 0 ]; then
    result="ok"; passed=$((passed + 1))
  else
    result="CRASH (see $ROOT/tests/fuzz/crashes/$name/)"; failed=$((failed + 1))
  fi
  printf '%-26s %12s %10s %8s %8s %8s  %s\n' "$name" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
  if [ "$status" -ne 0 ]; then
    grep -E 'ERROR|SUMMARY|property violated|runtime error|Test unit written' "$log" | head -n 8 | sed 's/^/    /'
    # The scratch directory goes at exit: the campaign's log stays with the other test logs.
    kept="${MPSEQ_TEST_LOGS:-$ROOT/build/test-logs}/fuzz/$name.log"
    mkdir -p "$(dirname "$kept")" && cp "$log" "$kept"
    echo "FAIL $name: $kept"
  fi
done
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
