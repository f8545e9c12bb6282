# Shared by the render and viewer test scripts (sourced): arguments, a temporary folder, pass /
# fail counters and checks. Arguments: PATH/TO/gaitspace PATH/TO/png_probe SET.json
set -uo pipefail
bin=$1
probe=$2
set_json=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL $*"; }

run() {  # run NAME EXPECTED_EXIT COMMAND...: stdout, stderr in $tmp/out, $tmp/err
  local name=$1 want=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [[ $got == "$want" ]]; then ok; else bad "$name: exit $got, expected $want"; head -5 "$tmp/err"; fi
}

one_line_error() {  # one_line_error NAME PATTERN: stderr is one line matching PATTERN
  if [[ $(wc -l <"$tmp/err") == 1 ]] && grep -qE -- "$2" "$tmp/err"; then ok; else bad "$1: stderr not one line matching '$2':"; cat "$tmp/err"; fi
}

finish() {  # finish NAME: the summary line and the exit code
  echo "$1: $passed passed, $failed failed"
  (( failed == 0 ))
}

[[ -f $set_json ]] || { echo "gait set missing: $set_json"; exit 1; }
