#!/usr/bin/env bash
# Mode of gas invasion against grain size (the seed's Figure 6): the
# gas-fracture sample (cases/gas_fracture/case.opts: sigma_v = 100 kPa,
# sigma_h = 50 kPa, bonds of 100 kPa) with half the contacts bonded and
# the capillary entry of touching grains through the virtual aperture
# (-porenet_entry_law young-laplace-virtual), at several mean grain
# diameters. Everything mechanical is scale-invariant (the radii, the DEM
# step and the mass scaling follow d); the gas rate is scaled with d^2 so
# that the pore volumes fed per DEM step and the capillary number are the
# same at every size. Only capillarity, p_e ~ 4 gamma / (beta d), changes.
# Prints a table (one row per size) and writes
#   $out/order_parameters.png   three order parameters against d
#   $out/end_members.png        the finest and the coarsest sample at the end
#   cases/gas_grain_size/run.sh [dempore options]
#   DIAMETERS_UM="20 1000" JOBS=1 cases/gas_grain_size/run.sh
source "$(dirname "$0")/../dempore_case.sh"
diameters=${DIAMETERS_UM:-20 40 80 160 400 1000}
for d in $diameters; do
  awk -v d="$d" -v o="$out/d$d" 'BEGIN { r = 0.5e-6 * d
    printf "%s -porenet_entry_law young-laplace-virtual -bond_fraction 0.5 -dem_rmin %g -dem_rmax %g -gas_rate %g -coupler_steps 400000\n", o, 0.8 * r, 1.2 * r, 3e-8 * (r / 5e-4)^2 }'
done | gas_runs "$@"
/usr/bin/python3 "$here/plot.py" "$out" $diameters
