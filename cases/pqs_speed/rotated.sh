#!/bin/sh
# Orientation dependence of the level set's entry curvature: the two-disk
# throat (unit disks, gap 0.3, 2/g = 6.667) with its throat line turned by
# ANGLES degrees from the y axis; the disks are cut by the bottom and top
# walls so the throat is the only path. Prints one line per angle and grid.
# Usage: rotated.sh [path/to/pqs]   GRIDS="20 40" ANGLES="0 15 30 45"
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pqs=${1:-$here/../../build/pqs/pqs}
cd "$here"
for a in ${ANGLES:-0 15 30 45}; do
  awk -v a="$a" 'BEGIN { t = a * 3.14159265358979 / 180; h = 1.15;
    print "box -1.8 1.8 -1.5 1.5";
    printf "%.17g %.17g 1\n%.17g %.17g 1\n", -h * sin(t), -h * cos(t), h * sin(t), h * cos(t) }' > rot$a.pack
  for n in ${GRIDS:-20 40}; do
    c=$("$pqs" -pqs_pack rot$a.pack -pqs_cells_per_radius $n -pqs_c_start 6 -pqs_c_step 0.1 -pqs_c_max 7.5 -pqs_sw_jump 1 -pqs_c_tol 2e-3 -pqs_out out_rot | tail -1)
    awk -v a=$a -v n=$n -v c="${c#percolation_curvature=}" 'BEGIN { printf "angle %2d R/%d C_crit %s error %+.2f%%\n", a, n, c, 100 * (c - 2 / 0.3) / (2 / 0.3) }'
  done
done
