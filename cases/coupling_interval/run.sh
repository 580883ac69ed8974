#!/usr/bin/env bash
# Speed against error: the uniaxial flow test (cases/uniaxial_flow) at
# coupling intervals of 1000, 100, 10 and 1 DEM steps, and with the
# undrained split (-coupler_undrained_split) at 1000, 100 and 10. Prints one
# row per run: wall time, the coupler's share, and the errors against 1D
# diffusion; writes $out/coupling_interval.png (inflow and outflow of every
# run against 1D diffusion). Choose the runs with INTERVALS="10 100:split"
# (N:split for the split).
#   cases/coupling_interval/run.sh [dempore options]  -> table on stdout, runs in out/
source "$(dirname "$0")/../dempore_case.sh"
printf "%-12s %9s %9s %9s %9s %9s %9s\n" interval wall_s coupler err_qin err_qout err_p c_fit/c
for run in ${INTERVALS:-1000 100 10 1 1000:split 100:split 10:split}; do
  n=${run%%:*} split=()
  [ "$run" = "$n" ] || split=(-coupler_undrained_split)
  o="$out/interval_${run/:/_}"
  mkdir -p "$o"
  start=$(date +%s.%N)
  if ! "$dempore" -options_file "$top/cases/uniaxial_flow/case.opts" -coupler_interval "$n" "${split[@]}" -dempore_out "$o" "$@" >"$o/run.log" 2>&1; then
    printf "%-12s failed at step %s: %s\n" "${run/:/ }" "$(grep '^t ' "$o/run.log" | tail -1 | awk '{print $5}')" \
      "$(grep -m1 -A1 'Error Message' "$o/run.log" | tail -1 | sed 's/^\[0\]PETSC ERROR: //; s/;.*//')"
    continue
  fi
  t=$(seconds_since "$start")
  last=$(grep '^k=' "$o/run.log")
  share="$(progress "$o/run.log" coupler)%"
  awk -v n="${run/:/ }" -v t="$t" -v share="$share" -v ei="$(get err_qin)" -v eo="$(get err_qout)" \
    -v ep="$(get err_p)" -v cf="$(get c_fit)" -v c="$(get c)" 'BEGIN { printf "%-12s %9.1f %9s %9.4f %9.4f %9.4f %9.4f\n", n, t, share, ei, eo, ep, cf / c }'
done
runs=()
for run in ${INTERVALS:-1000 100 10 1 1000:split 100:split 10:split}; do runs+=("interval_${run/:/_}"); done
/usr/bin/python3 "$here/plot.py" "$out" "${runs[@]}"
