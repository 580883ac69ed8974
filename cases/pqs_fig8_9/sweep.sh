#!/bin/sh
# The coupled Figure 8 run against its two free parameters: the curvature
# step dC (one kinematic displacement round per accepted step) and C_kin
# (a half-wetted grain's displacement per round). Each run starts at the
# seed's first curvature, 2.36, with run.sh's options (options.sh). Prints
# a Markdown table, one row per pair, with the displacement per unit
# curvature C_kin/dC, the percolation curvature, Sw at the
# last step, the steps that hit -pqs_max_it and the wall time, and writes
# it to sweep.md. Outputs in sweep/.
# Usage: sweep.sh [path/to/pqs]   PAIRS="dC:C_kin ..." (default below)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pqs=${1:-$here/../../build/pqs/pqs}
PAIRS=${PAIRS:-"0.5:0.05 0.5:0.1 0.5:0.2 0.2:0.05 0.2:0.1 0.1:0.025 0.1:0.05 0.1:0.1 0.05:0.025"}
cd "$here"
. ./options.sh
mkdir -p sweep
{
  echo "| dC | C_kin | C_kin/dC | percolation C | Sw last | steps | not converged | wall s |"
  echo "|---|---|---|---|---|---|---|---|"
} > sweep.md
for p in $PAIRS; do
  dc=${p%:*}; k=${p#*:}; out=sweep/d${dc}_k$k
  /usr/bin/time -f "%e" -o $out.time "$pqs" $(fig8_options "$dc") -pqs_ckin "$k" -pqs_out $out > $out.log 2>&1 || { cat $out.log; exit 1; }
  c=$(tail -n 1 $out.log | sed 's/percolation_curvature=//')
  awk -F, -v dc="$dc" -v k="$k" -v c="$c" -v w="$(cat $out.time)" 'NR > 1 { sw = $2; n++; nc += ($7 == 0) } END {
    printf "| %s | %s | %.2f | %s | %.3f | %d | %d | %.1f |\n", dc, k, k / dc, c, sw, n, nc, w }' $out/pqs.csv >> sweep.md
done
cat sweep.md
