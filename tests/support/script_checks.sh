# Sourced by the test scripts on the real binary (tests/cli, tests/render, tests/viewer,
# tests/report): a temporary folder $tmp removed on exit, pass / fail counters and the checks of
# the CLI contract (DESIGN §5: an exit code; one line on stderr naming what is wrong).
set -uo pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL $*"; }

run() {  # run NAME WANT COMMAND...: the exit code matches WANT ("0", or e.g. "0|1"); output in $tmp/out, $tmp/err
  local name=$1 want=$2
  shift 2
  local t0=$EPOCHREALTIME
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  # GAITSPACE_SCRIPT_TIMES=FILE: each command's wall time (s) and name appended, to find the slow ones.
  [[ -n ${GAITSPACE_SCRIPT_TIMES:-} ]] && awk -v a="$t0" -v b="$EPOCHREALTIME" -v n="$name" 'BEGIN { printf "%.2f %s\n", b - a, n }' >>"$GAITSPACE_SCRIPT_TIMES"
  if [[ $got =~ ^($want)$ ]]; then ok; else bad "$name: exit $got, expected $want"; head -5 "$tmp/err"; fi
}

one_line_error() {  # one_line_error NAME PATTERN: stderr is one line matching PATTERN (extended regex)
  if [[ $(wc -l <"$tmp/err") == 1 ]] && grep -qE -- "$2" "$tmp/err"; then ok; else bad "$1: stderr is not one line matching '$2':"; cat "$tmp/err"; fi
}

finish() {  # finish NAME: the summary line and the exit code
  echo "$1: $passed passed, $failed failed"
  (( failed == 0 ))
}
