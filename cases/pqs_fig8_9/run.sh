#!/bin/sh
# Figures 8 and 9 of the seed: drainage of a triangular pack of unit disks
# (gap 2/11, so 2/g = 11) with one disk of the first column offset, with
# stationary grains and with the kinematic grain rule. Writes
# stationary/ and coupled/ (pqs.csv, snapshots, log.txt) and fig9.png.
# Usage: run.sh [path/to/pqs]   (default: ../../build/pqs/pqs)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pqs=${1:-$here/../../build/pqs/pqs}
CPR=${CPR:-20}      # grid cells per disk radius (gap = 3.6 cells at 20)
CKIN=${CKIN:-0.05}  # C_kin: displacement of a half-wetted grain (radii)
PY=${PY:-/usr/bin/python3}  # needs matplotlib (Debian python3-matplotlib)
cd "$here"
$PY make_pack.py fig8.pack
# the seed's first curvature, 2.36; its snapshots (6.36, 8.56) lie on steps
# of 0.1 from there. Every accepted step is one round of grain moves, so
# the coupled result depends on C_kin / DC (sweep.sh)
DC=${DC:-0.1}
common="-pqs_pack fig8.pack -pqs_cells_per_radius $CPR -pqs_c_start 2.36 -pqs_c_step $DC -pqs_c_max 12 -pqs_c_tol 5e-3 -pqs_sw_jump 0.05 -pqs_snapshots 6.36"
"$pqs" $common -pqs_ckin 0 -pqs_out stationary | tee stationary.log
"$pqs" $common -pqs_ckin "$CKIN" -pqs_out coupled | tee coupled.log
$PY plot.py fig9.png stationary coupled
