#!/usr/bin/env bash
# Speed against error: the uniaxial flow test (cases/uniaxial_flow) at
# coupling intervals of 1000, 100, 10 and 1 DEM steps. Prints one row per
# interval: wall time, the coupler's share, and the errors against 1D
# diffusion. Override the intervals with INTERVALS="10 100".
#   cases/coupling_interval/run.sh [dempore options]  -> table on stdout, runs in out/
source "$(dirname "$0")/../dempore_case.sh"
printf "%-9s %9s %9s %9s %9s %9s %9s\n" interval wall_s coupler err_qin err_qout err_p c_fit/c
for n in ${INTERVALS:-1000 100 10 1}; do
  o="$out/interval_$n"
  mkdir -p "$o"
  start=$(date +%s.%N)
  if ! "$dempore" -options_file "$top/cases/uniaxial_flow/case.opts" -coupler_interval "$n" -dempore_out "$o" "$@" >"$o/run.log" 2>&1; then
    printf "%-9s failed at step %s: %s\n" "$n" "$(grep '^t ' "$o/run.log" | tail -1 | awk '{print $5}')" \
      "$(grep -m1 -A2 'Error Message' "$o/run.log" | tail -1 | sed 's/^\[0\]PETSC ERROR: //')"
    continue
  fi
  end=$(date +%s.%N)
  last=$(grep '^k=' "$o/run.log")
  share=$(grep '^t ' "$o/run.log" | tail -1 | sed 's/.*coupler *//')
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<" $last"; }
  awk -v n="$n" -v t="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" -v share="$share" -v ei="$(get err_qin)" -v eo="$(get err_qout)" \
    -v ep="$(get err_p)" -v cf="$(get c_fit)" -v c="$(get c)" 'BEGIN { printf "%-9s %9.1f %9s %9.4f %9.4f %9.4f %9.4f\n", n, t, share, ei, eo, ep, cf / c }'
done
