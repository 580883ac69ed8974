#!/usr/bin/env bash
# Fracture pattern against the stress state (the seed's Figures 4 and 5):
# the gas-fracture case under sigma_h = sigma_v / 2 and sigma_h = sigma_v,
# three pack realisations each, with the injector at the sample's centre
# (room on every side for radial fractures). Prints one row per run and the means per
# stress state, and writes $out/stress_states.png: the last frame of each
# run and, on one polar plot per stress state, the directions from the
# injector to the invaded pores, with the orientation tensor's eigenvalue
# ratio (1 = no preferred direction).
#   cases/gas_stress/run.sh [dempore options]
#   SEEDS="1 2" STEPS=200000 cases/gas_stress/run.sh
source "$(dirname "$0")/../dempore_case.sh"
seeds=${SEEDS:-1 2 3}
for sh in 5e4 1e5; do
  for s in $seeds; do echo "$out/sh${sh}_s$s -dem_sigma_h $sh -dem_seed $s -gas_injector 0.5,0.5 -coupler_steps ${STEPS:-400000}"; done
done | gas_runs "$@"
/usr/bin/python3 "$here/plot.py" "$out" $seeds
