#!/usr/bin/env bash
# Issue 3's target in one command: mpseq's conditioning against numpy's, run back to back in pairs
# (this machine's speed drifts by up to 50 % from minute to minute, so only same-window ratios mean
# anything). Prints, per pair, numpy's median, mpseq's median and the ratio at 7/20 and 7/35.
# Usage: bench/condition_vs_numpy.sh [pairs=5]   Environment: MPSEQ_BENCH (default build-perf/bench/mpseq_bench)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BENCH="${MPSEQ_BENCH:-$ROOT/build-perf/bench/mpseq_bench}"
pairs="${1:-5}"
[ -x "$BENCH" ] || { echo "no benchmark binary at $BENCH (scripts/setup.sh build-perf)" >&2; exit 2; }
/usr/bin/python3 -c 'import numpy' 2>/dev/null || { echo "needs Debian's python3-numpy" >&2; exit 2; }
printf '%-5s %12s %12s %7s %12s %12s %7s\n' pair numpy_7/20 mpseq_7/20 ratio numpy_7/35 mpseq_7/35 ratio
for p in $(seq 1 "$pairs"); do
  np_out="$(/usr/bin/python3 "$ROOT/bench/numpy_reference.py")"
  mp_out="$("$BENCH" --benchmark_filter='BM_ProMPCondition/7/' --benchmark_repetitions=5 \
                     --benchmark_report_aggregates_only=true 2>/dev/null)"
  np20=$(awk '/7\/20/ {print $5}' <<<"$np_out"); np35=$(awk '/7\/35/ {print $5}' <<<"$np_out")
  mp20=$(awk '/7\/20_median/ {print $2}' <<<"$mp_out"); mp35=$(awk '/7\/35_median/ {print $2}' <<<"$mp_out")
  awk -v p="$p" -v a="$np20" -v b="$mp20" -v c="$np35" -v d="$mp35" \
    'BEGIN { printf "%-5s %9s us %9s us %6.1fx %9s us %9s us %6.1fx\n", p, a, b, a / b, c, d, c / d }'
done
