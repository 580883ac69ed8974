#!/usr/bin/env bash
# Speed against the invaded pattern for the gas-fracture case: the coupling
# interval (DEM steps between brine solves and invasion bursts) against the
# pattern's statistics, the wall time and the share of it in the coupler.
#   cases/gas_speed/run.sh [dempore options]   -> table on stdout
#   INTERVALS="5 10" cases/gas_speed/run.sh    -> other intervals
source "$(dirname "$0")/../dempore_case.sh"
printf "%9s %8s %9s %8s %7s %9s %8s %15s\n" interval wall_s coupler invaded broken axis_deg aspect bonds_per_pore
for n in ${INTERVALS:-2 5 10 20 40}; do
  o="$out/i$n"
  mkdir -p "$o"
  start=$(date +%s.%N)
  "$dempore" -options_file "$top/cases/gas_fracture/case.opts" -coupler_interval "$n" -dempore_out "$o" "$@" >"$o/run.log" 2>&1 ||
    { echo "interval $n: failed, see $o/run.log"; continue; }
  end=$(date +%s.%N)
  last=$(grep '^axis_angle_deg=' "$o/run.log")
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<" $last"; }
  share=$(grep '^t ' "$o/run.log" | tail -1 | sed 's/.*coupler *//')
  awk -v n="$n" -v t="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" -v sh="$share" -v inv="$(get invaded_pores)" -v br="$(get broken_bonds)" \
    -v ax="$(get axis_angle_deg)" -v ar="$(get aspect_ratio)" -v bp="$(get bonds_per_pore)" 'BEGIN { printf "%9s %8.1f %9s %8s %7s %9s %8s %15s\n", n, t, sh, inv, br, ax, ar, bp }'
done
