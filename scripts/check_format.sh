#!/usr/bin/env bash
# The format gate: the C++ lines changed since a base must be as clang-format (the checked-in
# .clang-format) writes them. Only changed lines are judged (git-clang-format --diff), so a change
# is held to the format without reformatting the rest of the files it touches: many files predate
# the gate (scripts/format_pending.txt lists them; remove a file there once it is formatted).
#
# The base, the first that exists:
#   1. the argument, or $MPSEQ_FORMAT_BASE (CI on a branch: origin/main);
#   2. the merge-base of HEAD with origin/main, or with main, when HEAD is not on it (a branch);
#   3. HEAD's parent: the last commit (CI on main, or a clone with some history);
#   4. none, in a clone of depth 1: then every C++ file not in scripts/format_pending.txt is
#      checked whole, which needs no history at all.
# Usage: scripts/check_format.sh [BASE]       Fix: git clang-format BASE (or clang-format -i FILE)
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
FORMAT="$(command -v clang-format || command -v clang-format-14 || true)"
GIT_FORMAT="$(command -v git-clang-format || command -v git-clang-format-14 || true)"
if [ -z "$FORMAT" ] || [ -z "$GIT_FORMAT" ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang-format
  FORMAT="$(command -v clang-format)"; GIT_FORMAT="$(command -v git-clang-format)"
fi
EXTENSIONS="cpp,hpp,h,cc"

commit() { git rev-parse -q --verify "$1^{commit}" 2>/dev/null; }
base="${1:-${MPSEQ_FORMAT_BASE:-}}"
if [ -z "$base" ]; then
  head="$(commit HEAD)"
  for ref in origin/main main; do
    if commit "$ref" >/dev/null; then
      mb="$(git merge-base HEAD "$ref" 2>/dev/null || true)"
      if [ -n "$mb" ] && [ "$mb" != "$head" ]; then base="$mb"; break; fi
    fi
  done
fi
[ -n "$base" ] || base="$(commit HEAD~1 || true)"

if [ -n "$base" ]; then
  echo "format: the lines changed since $(git log -1 --format='%h %s' "$base" | cut -c1-80)"
  diff="$("$GIT_FORMAT" --binary "$FORMAT" --diff --extensions "$EXTENSIONS" "$base" 2>&1)"
  if [[ "$diff" == diff* ]]; then
    echo "$diff"
    git diff --name-only "$base" | grep -E '\.(cpp|hpp|h|cc)$' | while read -r f; do
      grep -q "^diff --git a/$f " <<<"$diff" && echo "FAIL $f is not formatted (git clang-format $base)"
    done
    exit 1
  fi
  echo "format: ok ($diff)"
  exit 0
fi

echo "format: no base commit (a clone of depth 1): every C++ file not in scripts/format_pending.txt"
failed=0
while read -r f; do
  grep -qxF "$f" scripts/format_pending.txt && continue
  if ! "$FORMAT" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "FAIL $f is not formatted (clang-format -i $f)"
    failed=1
  fi
done < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc')
[ "$failed" -eq 0 ] && echo "format: ok"
exit "$failed"
