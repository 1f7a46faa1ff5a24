#!/usr/bin/env bash
# Reference results in the FMI Cross-Check layout for every platform of a
# .fmu (and `me` too once the modelDescription declares ModelExchange):
#   OUT/fmus/2.0/{cs,me}/{platform}/sma-actuator/<version>/SmaBipennateActuator/
# with the .fmu, _ref.csv (the native CLI's run of the paper protocol, not
# the FMU's), _in.csv (the voltage), _ref.opt and ReadMe.txt
# (cross_check.py lays them out). tests/python/test_cross_check.py checks
# the tree with fmpy.
#
# Usage: scripts/cross/cross-check.sh FMU OUT [CLI]
#   CLI: the sma-actuator executable (default $CARGO_TARGET_DIR/release/sma-actuator)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
[ $# -ge 2 ] || { echo "usage: $0 FMU OUT [CLI]" >&2; exit 2; }
fmu=$1 out=$2
cli=${3:-${CARGO_TARGET_DIR:-$root/target}/release/sma-actuator}
rm -rf "$out/fmus"
mkdir -p "$out"
"$cli" simulate --output-step 0.01 --csv "$out/native.csv" --plot "$out/native.png" >/dev/null
python3 "$here/cross_check.py" "$fmu" "$out/native.csv" "$out"
rm -f "$out/native.csv" "$out/native.png"
