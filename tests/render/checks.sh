# Shared by the render, viewer and report test scripts (sourced): their arguments, and the
# checks of tests/support/script_checks.sh. Arguments: PATH/TO/gaitspace PATH/TO/png_probe SET.json
source "$(dirname "${BASH_SOURCE[0]}")/../support/script_checks.sh"
bin=$1
probe=$2
set_json=$3
[[ -f $set_json ]] || { echo "gait set missing: $set_json"; exit 1; }
