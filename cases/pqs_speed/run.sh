#!/bin/sh
# Speed against error: grid spacings R/10..R/80 for the two-disk throat
# (unit disks, gap 0.3, 2/g = 6.667) and the Figure 8 pack (2/g = 11):
# error in the critical (percolation) curvature, wall time and peak memory
# (GNU time), as a Markdown table in table.md.
# Usage: run.sh [path/to/pqs]   GRIDS="10 20 40 80" PACKS="throat fig8"
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pqs=${1:-$here/../../build/pqs/pqs}
GRIDS=${GRIDS:-"10 20 40 80"}
PACKS=${PACKS:-"throat fig8"}
cd "$here"
times=$(mktemp)
trap 'rm -f "$times"' EXIT
printf 'box -1.2 1.2 -1.5 1.5\n0 -1.15 1\n0 1.15 1\n' > throat.pack
${PY:-/usr/bin/python3} ../pqs_fig8_9/make_pack.py fig8.pack
# pseudo-time steps: the work in the accepted steps, which the machine's
# load does not change (rejected refinement trials are not counted)
echo "| pack | R/dx | grid | C_crit | 2/g | error | pseudo-time steps | wall s | peak MB |" > table.md
echo "|---|---|---|---|---|---|---|---|---|" >> table.md
for p in $PACKS; do
  case $p in
  throat) exact=6.6666667; range="-pqs_c_start 5 -pqs_c_step 0.5 -pqs_c_max 8" ;;
  fig8) exact=11; range="-pqs_c_start 2 -pqs_c_step 0.5 -pqs_c_max 12" ;;
  esac
  for n in $GRIDS; do
    /usr/bin/time -f "%e %M" -o "$times" "$pqs" -pqs_pack $p.pack -pqs_cells_per_radius $n $range -pqs_c_tol 1e-3 -pqs_out out_${p}_$n > log_${p}_$n.txt 2>&1 || true
    c=$(tail -1 log_${p}_$n.txt | sed 's/percolation_curvature=//')
    grid=$(sed -n 's/.*grid \([0-9]* x [0-9]*\).*/\1/p' log_${p}_$n.txt)
    read -r wall kb < "$times"
    awk -F, -v p=$p -v n=$n -v g="$grid" -v c="$c" -v e=$exact -v w=$wall -v kb=$kb 'NR > 1 { it += $4 } END {
      err = (c == "none") ? "-" : sprintf("%+.2f%%", 100 * (c - e) / e);
      printf "| %s | %s | %s | %s | %.4g | %s | %d | %.1f | %.0f |\n", p, n, g, c, e, err, it, w, kb / 1024 }' out_${p}_$n/pqs.csv >> table.md
  done
done
cat table.md
