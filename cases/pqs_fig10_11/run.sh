#!/bin/sh
# Figures 10 and 11 of the seed: drainage of a cross-section of a dense
# random sphere packing (fig10.pack, made by make_pack.py, see its header),
# three disks removed at the inlet, stationary and coupled grains.
# Usage: run.sh [path/to/pqs]   (default: ../../build/pqs/pqs)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pqs=${1:-$here/../../build/pqs/pqs}
DX=${DX:-0.05}      # grid spacing: R/20 for the unit spheres' largest caps
CKIN=${CKIN:-0.05}  # C_kin: displacement of a half-wetted grain
PY=${PY:-/usr/bin/python3}  # needs numpy and matplotlib (Debian packages)
cd "$here"
[ -f fig10.pack ] || $PY make_pack.py fig10.pack 7
# the seed's first curvature, 2.48; its snapshot curvatures (3.68, 6.08)
# lie on steps of 0.1 or 0.2 from there, and the coupled result depends on
# C_kin / DC (../pqs_fig8_9/sweep.sh)
DC=${DC:-0.1}
common="-pqs_pack fig10.pack -pqs_dx $DX -pqs_c_start 2.48 -pqs_c_step $DC -pqs_c_max 12 -pqs_c_tol 2e-3 -pqs_snapshots 2.48,3.68"
"$pqs" $common -pqs_ckin 0 -pqs_out stationary | tee stationary.log
"$pqs" $common -pqs_ckin "$CKIN" -pqs_out coupled | tee coupled.log
$PY ../pqs_fig8_9/plot.py fig11.png stationary coupled
