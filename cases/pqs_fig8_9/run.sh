#!/bin/sh
# Figures 8 and 9 of the seed: drainage of a triangular pack of unit disks
# (gap 2/11, so 2/g = 11) with one disk of the first column offset, with
# stationary grains and with the kinematic grain rule. Writes
# stationary/ and coupled/ (pqs.csv, snapshots), their logs and fig9.png.
# Usage: run.sh [path/to/pqs]   (default: ../../build/pqs/pqs)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pqs=${1:-$here/../../build/pqs/pqs}
CKIN=${CKIN:-0.05}  # C_kin: displacement of a half-wetted grain (radii)
cd "$here"
# curvature step; every accepted step is one round of grain moves, so the
# coupled result depends on C_kin / DC (sweep.sh). CPR, PY: options.sh
DC=${DC:-0.1}
. ./options.sh
common="$(fig8_options "$DC") -pqs_snapshots 6.36"
"$pqs" $common -pqs_ckin 0 -pqs_out stationary | tee stationary.log
"$pqs" $common -pqs_ckin "$CKIN" -pqs_out coupled | tee coupled.log
$PY plot.py fig9.png stationary coupled
