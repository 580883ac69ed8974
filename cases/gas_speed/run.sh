#!/usr/bin/env bash
# Speed against the invaded pattern for the gas-fracture case: the coupling
# interval (DEM steps between brine solves and invasion bursts) and the
# burst cap (-gas_burst_cap: pores one burst may enter) against the
# pattern's statistics, the wall time and the share of it in the coupler.
#   cases/gas_speed/run.sh [dempore options]   -> table on stdout
#   RUNS="5 10 5:2" cases/gas_speed/run.sh     -> other runs (N:C: interval N, cap C)
source "$(dirname "$0")/../dempore_case.sh"
printf "%9s %4s %8s %9s %8s %7s %9s %8s %15s %7s\n" interval cap wall_s coupler invaded broken axis_deg aspect bonds_per_pore capped
for run in ${RUNS:-2 5 10 20 40 5:1 5:2 5:4}; do
  n=${run%%:*} cap=0
  [ "$run" = "$n" ] || cap=${run#*:}
  o="$out/i${n}_c$cap"
  mkdir -p "$o"
  start=$(date +%s.%N)
  "$dempore" -options_file "$top/cases/gas_fracture/case.opts" -coupler_interval "$n" -gas_burst_cap "$cap" -dempore_out "$o" "$@" >"$o/run.log" 2>&1 ||
    { echo "interval $n cap $cap: failed, see $o/run.log"; continue; }
  t=$(seconds_since "$start")
  last=$(grep '^axis_angle_deg=' "$o/run.log")
  share="$(progress "$o/run.log" coupler)%"
  awk -v n="$n" -v c="$([ "$cap" = 0 ] && echo - || echo "$cap")" -v t="$t" -v sh="$share" \
    -v inv="$(get invaded_pores)" -v br="$(get broken_bonds)" -v ax="$(get axis_angle_deg)" -v ar="$(get aspect_ratio)" -v bp="$(get bonds_per_pore)" \
    -v cp="$(get capped_bursts)" 'BEGIN { printf "%9s %4s %8.1f %9s %8s %7s %9s %8s %15s %7s\n", n, c, t, sh, inv, br, ax, ar, bp, cp }'
done
