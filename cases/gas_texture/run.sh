#!/usr/bin/env bash
# Failure against bond strength and texture (the seed asks how failure
# depends on bond strength, and whether layering makes it preferential):
#  1. the gas-fracture case (every contact bonded, sigma_h = sigma_v / 2)
#     with bonds of 25 to 400 kPa (tensile = shear strength);
#  2. a layered sample, fine grains (40 um) over coarse (160 um), the top
#     30 % of the height fine, half the contacts bonded, the virtual entry
#     law (as in cases/gas_grain_size), against the coarse sample alone;
#     gas enters in the coarse layer.
# Prints a short table for each and writes $out/layered.png.
#   cases/gas_texture/run.sh [dempore options]
source "$(dirname "$0")/../dempore_case.sh"
strengths=${STRENGTHS:-25e3 50e3 1e5 2e5 4e5}
capillary="-porenet_entry_law young-laplace-virtual -bond_fraction 0.5 -dem_rmin 6.4e-5 -dem_rmax 9.6e-5 -gas_rate 7.68e-10"
{
  for t in $strengths; do echo "$out/bond$t -bond_sigma_t $t -bond_tau $t -coupler_steps 400000"; done
  echo "$out/uniform $capillary -coupler_steps 800000"
  echo "$out/layered $capillary -dem_grains 1000 -dem_layer_fraction 0.3 -dem_layer_scale 0.25 -coupler_steps 800000"
} | gas_runs "$@"
/usr/bin/python3 "$here/plot.py" "$out" $strengths
