# Sourced by the sweep CLI tests: a temporary folder, pass/fail counters and the two checks of
# the CLI contract (an exit code; one line on stderr matching a pattern). Sets bin, data, tmp.
set -uo pipefail
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL $*"; }

expect_exit() {  # expect_exit NAME WANT COMMAND...: WANT may be "0|1"
  local name=$1 want=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [[ $got =~ ^($want)$ ]]; then ok; else bad "$name: exit $got, expected $want"; head -5 "$tmp/err"; fi
}
one_line_error() {  # one_line_error NAME PATTERN
  if [[ $(wc -l <"$tmp/err") == 1 ]] && grep -qE -- "$2" "$tmp/err"; then ok; else bad "$1: stderr is not one line matching '$2':"; cat "$tmp/err"; fi
}
