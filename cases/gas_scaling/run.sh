#!/usr/bin/env bash
# Cost of the gas-injection scene against the number of grains: the default
# gas-fracture case (cases/gas_fracture/case.opts: random bonded sample,
# twice as tall as wide, gas fed at the bottom centre) at each of SIZES
# grains, STEPS DEM steps of the scene each after the sample's preparation.
# Prints the whole run's wall time, the scene's wall time per DEM step and
# per grain and DEM step (the progress line's mean over the scene; the
# coupling interval is case.opts's or a -coupler_interval given here), the
# shares of the coupler and of the pore network in it, and the pattern the
# gas made, so that the cost can be read against the grains.
#   SIZES="400 1600 6400" STEPS=100000 cases/gas_scaling/run.sh [dempore options]
source "$(dirname "$0")/../dempore_case.sh"
steps=${STEPS:-100000}
report=$((steps >= 10 ? steps / 10 : steps))
interval=$(awk '$1 == "-coupler_interval" { print $2 }' "$top/cases/gas_fracture/case.opts")
args=("$@")
for ((i = 0; i + 1 < ${#args[@]}; i++)); do [ "${args[i]}" = -coupler_interval ] && interval=${args[i + 1]}; done
printf "%7s %8s %11s %16s %8s %8s %8s %7s %12s\n" grains wall_s "scene ms/st" "us/(grain st)" coupler network invaded broken breakthrough
for n in ${SIZES:-400 1600 6400}; do
  o="$out/n$n"
  mkdir -p "$o"
  start=$(date +%s.%N)
  "$dempore" -options_file "$top/cases/gas_fracture/case.opts" -dem_grains "$n" -coupler_steps "$steps" -coupler_report "$report" \
    -dempore_out "$o" "$@" >"$o/run.log" 2>&1 || { echo "$n grains: failed, see $o/run.log"; continue; }
  t=$(seconds_since "$start")
  last=$(grep '^axis_angle_deg=' "$o/run.log")
  grep -q '^t ' "$o/run.log" || { echo "$n grains: no progress line, see $o/run.log"; continue; }
  awk -v n="$n" -v t="$t" -v iv="$interval" -v ms="$(progress "$o/run.log" ms)" \
    -v cs="$(progress "$o/run.log" coupler)" -v ns="$(progress "$o/run.log" network)" \
    -v inv="$(get invaded_pores)" -v br="$(get broken_bonds)" -v bt="$(get breakthrough)" \
    'BEGIN { printf "%7d %8.1f %11.4f %16.3f %7.1f%% %7.1f%% %8s %7s %12s\n", n, t, ms / iv, 1e3 * ms / iv / n, cs, ns, inv, br, bt }'
done
