#!/usr/bin/env bash
# Terzaghi consolidation of the bonded sample: degree of consolidation
# against the time factor and pressure profiles, DEM-coupled (dots) against
# Terzaghi's solution with the DEM's measured K_v and alpha and the
# network's k and n (lines).
#   cases/terzaghi/run.sh [dempore options]  -> cases/terzaghi/out/
source "$(dirname "$0")/../dempore_case.sh"
"$dempore" -options_file "$here/case.opts" -dempore_out "$out" "$@" | tee "$out/run.log"
/usr/bin/python3 "$here/plot.py" "$out"
