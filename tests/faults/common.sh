# Sourced by the fault tests: the server helpers, pass/fail bookkeeping and upload bodies.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
source "$ROOT/scripts/lib/mpseq_serve.sh"

passed=0
failed=0
check() {  # check NAME COMMAND...: passes when the command succeeds
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); echo "PASS $name"; else failed=$((failed + 1)); echo "FAIL $name"; fi
}
equals() { [ "$1" = "$2" ] || { echo "  expected '$2', got '$1'" >&2; return 1; }; }
matches() { grep -Eqi -- "$2" <<<"$1" || { echo "  '$1' does not match /$2/" >&2; return 1; }; }
finish() {  # prints the closing line and exits with the verdict
  echo "$1: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}

# A distinct, valid grammar per name; `width` terminals on the right-hand side make it bigger.
grammar_body() {
  local name="$1" width="${2:-3}"
  jq -cn --arg name "$name" --argjson width "$width" \
    '{name: $name, start: ["S"],
      rules: [{lhs: "S", rhs: [range(0; $width) | "t\(.)_\($name | gsub("[^a-z0-9]"; "_"))"], p: 1.0}]}'
}

# A distinct, valid one-dimensional ProMP library per name (the mean carries the name's number).
library_body() {
  local name="$1" value="${2:-0}"
  jq -cn --arg name "$name" --argjson v "$value" \
    '{name: $name, dims: ["x"],
      primitives: {a: {type: "promp", basis: {n: 2, overlap: 0.7}, mean: [$v, ($v + 1)],
                       cov: [[0.01, 0], [0, 0.01]], noise: 1e-6}}}'
}

# upload KIND BODY -> prints "STATUS ID" (ID empty unless 200/201); never fails the script.
upload() {
  local kind="$1" body="$2" out
  out=$(curl -s -m 10 -H 'Content-Type: application/json' --data-binary "$body" -w '\n%{http_code}' \
             "$BASE/v1/$kind" 2>/dev/null) || { echo "000 "; return 0; }
  local code="${out##*$'\n'}" answer="${out%$'\n'*}" id=""
  if [ "$code" = 200 ] || [ "$code" = 201 ]; then id=$(jq -r '.id // empty' <<<"$answer" 2>/dev/null); fi
  echo "$code $id"
}

# SQLite's full integrity check of a store file; prints its verdict ("ok" when sound).
integrity() { sqlite3 "file:$1?mode=ro" 'PRAGMA integrity_check;' 2>&1 | head -n 5 | tr '\n' ' ' | sed 's/ $//'; }
