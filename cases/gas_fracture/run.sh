#!/usr/bin/env bash
# Gas injection into the bonded, brine-saturated sample under sigma_h <
# sigma_v (case.opts): the picture at three times (grains, broken bonds red,
# gas-invaded pores green) and, as the last line, the measured shape:
# axis_angle_deg (major axis of the invaded pores from vertical), branches
# (separate gas paths crossing a circle of 3 mean diameters around the injector),
# aspect_ratio, broken_bonds (during the injection), invaded_pores,
# breakthrough, entered (pores the membrane entered, counting re-entries),
# and the mode of invasion: bonds_per_pore, displacement_over_d (mean grain
# displacement less the sample's drift, over the mean diameter) and
# bond_opened_fraction (gas-region throats opened by a broken bond), and
# brine_balance (largest change of the brine in and out of the network
# over the gas volume: mass conservation).
#   cases/gas_fracture/run.sh [dempore options, e.g. -dem_sigma_h 1e5 -dem_seed 2]
source "$(dirname "$0")/../dempore_case.sh"
"$dempore" -options_file "$here/case.opts" -dempore_out "$out" "$@" >"$out/run.log" 2>&1 || { tail -20 "$out/run.log"; exit 1; }
/usr/bin/python3 "$here/plot.py" "$out" "$out/gas_fracture.png" >/dev/null
grep -E '^  gas:|^t ' "$out/run.log" | tail -2
echo "figure: $out/gas_fracture.png, frames: $out/dempore.h5"
grep '^axis_angle_deg=' "$out/run.log"
