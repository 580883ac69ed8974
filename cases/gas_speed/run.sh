#!/usr/bin/env bash
# Speed against the invaded pattern for the gas-fracture case: coupling
# interval (DEM steps) and invasion-burst cap per interval against the
# pattern's statistics and the wall time.
#   cases/gas_speed/run.sh [dempore options]   -> table on stdout
source "$(dirname "$0")/../dempore_case.sh"
printf "%9s %7s %8s %9s %8s %7s %9s %8s\n" interval bursts wall_s coupler invaded broken axis_deg aspect
for cfg in ${CONFIGS:-5:20 10:20 20:20 10:5 10:1}; do
  n=${cfg%:*} cap=${cfg#*:}
  o="$out/i${n}_b$cap"
  mkdir -p "$o"
  start=$(date +%s.%N)
  "$dempore" -options_file "$top/cases/gas_fracture/case.opts" -coupler_interval "$n" -gas_bursts "$cap" -dempore_out "$o" "$@" >"$o/run.log" 2>&1 ||
    { echo "interval $n bursts $cap: failed, see $o/run.log"; continue; }
  end=$(date +%s.%N)
  last=$(grep '^axis_angle_deg=' "$o/run.log")
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<" $last"; }
  share=$(grep '^t ' "$o/run.log" | tail -1 | sed 's/.*coupler *//')
  awk -v n="$n" -v c="$cap" -v t="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" -v sh="$share" -v inv="$(get invaded_pores)" -v br="$(get broken_bonds)" \
    -v ax="$(get axis_angle_deg)" -v ar="$(get aspect_ratio)" 'BEGIN { printf "%9s %7s %8.1f %9s %8s %7s %9s %8s\n", n, c, t, sh, inv, br, ax, ar }'
done
