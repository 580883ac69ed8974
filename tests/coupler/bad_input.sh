#!/usr/bin/env bash
# dempore on bad options and inputs: a one-line message naming the option
# or file, exit status 1, no crash, before any LIGGGHTS work starts.
set -u
dempore=$1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() { # expect <pattern> <args...>
  local pattern=$1
  shift
  out=$("$dempore" -dempore_out "$tmp/out" "$@" 2>&1)
  rc=$?
  if [ $rc -eq 0 ] || [ $rc -gt 128 ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAIL: dempore $* (exit $rc) did not say '$pattern':"
    echo "$out" | head -5
    fail=1
  else
    echo "ok: dempore $* -> $(grep -m1 -- "$pattern" <<<"$out" | sed 's/^\[0\]PETSC ERROR: //')"
  fi
}
expect "unknown option(s): -dem_grain" -dem_grain 10
expect "unknown scene 'nope'" -dempore_scene nope
expect "unknown bond law 'glue'" -bond_law glue
expect "cannot read the LIGGGHTS input" -dempore_inputs "$tmp/none"
expect "dem_rmin" -dem_rmin 2e-3 -dem_rmax 1e-3
expect "drop -porenet_thickness" -porenet_thickness 1e-3
expect "uniaxial_p_in" -uniaxial_p_in 1e6
expect "must be a multiple of -coupler_report" -dempore_checkpoint 15000 -coupler_report 10000
expect "name the checkpoint's .h5 file" -dempore_restart "$tmp/run.restart"
expect "is single-fluid" -dempore_scene gas-injection -coupler_undrained_split
expect "-porenet_split_sweeps 0 must be at least 1" -porenet_split_sweeps 0
expect "-gas_burst_cap -1 must be >= 0" -dempore_scene gas-injection -gas_burst_cap -1
expect "-gas_injector_radius -1. must be >= 0" -dempore_scene gas-injection -gas_injector_radius -1
expect "drop -pc_type" -porenet_factor_updates -pc_type jacobi
expect "-dem_lattice takes grains of one radius" -dem_lattice
expect "make no lattice within a factor 1.5" -dem_lattice -dem_rmin 5e-4 -dem_rmax 5e-4 -dem_grains 199
expect "-dem_drained_max_steps 2000000 must be positive" -dem_drained_tol 0
expect "-bond_weibull_m -1. must be >= 0" -bond_weibull_m -1
# -help lists the parameters of every part and exits 0
out=$("$dempore" -help 2>&1)
for key in -dem_grains -bond_sigma_t -coupler_interval -porenet_viscosity -uniaxial_p_in -terzaghi_q -gas_rate -porenet_surface_tension -dempore_scene -dempore_checkpoint -dempore_restart -coupler_undrained_split -gas_burst_cap -gas_injector_radius -porenet_factor_updates -dem_lattice -dem_drained_tol -dem_prep_min_steps; do
  grep -q -- "$key" <<<"$out" || { echo "FAIL: -help does not list $key"; fail=1; }
done
exit $fail
