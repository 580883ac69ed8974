#!/usr/bin/env bash
# Uniaxial flow test, the seed's Figures 1 and 2: inflow and outflow rates
# against time and pressure profiles at several times, DEM-coupled (dots)
# against 1D diffusion with the DEM's measured K_v, alpha and the network's
# k and n (lines).
#   cases/uniaxial_flow/run.sh [dempore options]  -> cases/uniaxial_flow/out/
# Extra options override case.opts (e.g. -coupler_interval 100).
source "$(dirname "$0")/../dempore_case.sh"
"$dempore" -options_file "$here/case.opts" -dempore_out "$out" "$@" | tee "$out/run.log"
/usr/bin/python3 "$here/plot.py" "$out"
