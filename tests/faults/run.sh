#!/usr/bin/env bash
# Every fault test (issue 7): kill -9 during uploads, full and read-only data directories, and a
# 60 s soak of valid and hostile requests. Each ends with "N passed, N failed".
# Usage: tests/faults/run.sh [soak seconds=60]      (MPSEQ_BIN overrides build/mpseq)
set -uo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
status=0
for t in kill9_uploads.sh storage_faults.sh; do
  echo "== $t"
  "$HERE/$t" || status=1
done
echo "== soak.sh"
"$HERE/soak.sh" "${1:-60}" || status=1
exit "$status"
