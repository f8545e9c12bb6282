# Sourced by the sweep CLI tests: their arguments (bin, data) and the checks of
# tests/support/script_checks.sh.
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/../support/script_checks.sh"
