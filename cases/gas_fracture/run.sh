#!/usr/bin/env bash
# Gas injection into the bonded, brine-saturated sample under sigma_h <
# sigma_v (case.opts): the picture at three times (grains, broken bonds red,
# gas-invaded pores green) and, as the last line, the measured shape:
# axis_angle_deg (major axis of the invaded pores from vertical),
# aspect_ratio, broken_bonds, invaded_pores, breakthrough, bursts.
#   cases/gas_fracture/run.sh [dempore options, e.g. -dem_sigma_h 1e5 -dem_seed 2]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/setup.sh" >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=${OUT:-$here/out}
mkdir -p "$out"
"$top/build/coupler/dempore" -options_file "$here/case.opts" -dempore_out "$out" "$@" >"$out/run.log" 2>&1 || { tail -20 "$out/run.log"; exit 1; }
/usr/bin/python3 "$here/plot.py" "$out" "$out/gas_fracture.png" >/dev/null
grep -E '^  gas:|^t ' "$out/run.log" | tail -2
echo "figure: $out/gas_fracture.png, frames: $out/dempore.h5"
grep '^axis_angle_deg=' "$out/run.log"
