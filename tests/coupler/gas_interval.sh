#!/usr/bin/env bash
# The invaded pattern's statistics converge with the coupling interval:
# the gas-fracture case (cases/gas_fracture, coupled every 5 DEM steps) at
# 2 and 5 steps must invade the same number of pores and break the same
# number of bonds within 10 % (measured: 36 and 37 pores, 123 bonds each;
# up to 40 steps 36 or 37 pores and 123 to 134 bonds, cases/gas_speed).
set -eu
dempore=$1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
opts=$(dirname "$0")/../../cases/gas_fracture/case.opts
for n in 2 5; do
  "$dempore" -options_file "$opts" -coupler_interval $n -dempore_out "$tmp/i$n" >"$tmp/i$n.log" 2>&1
  grep '^axis_angle_deg=' "$tmp/i$n.log" | sed "s/^/interval $n: /"
done
get() { sed -n "s/.* $2=\([^ ]*\).*/\1/p" <<<" $(grep '^axis_angle_deg=' "$tmp/i$1.log")"; }
fail=0
for key in invaded_pores broken_bonds; do
  a=$(get 2 $key) b=$(get 5 $key)
  ok=$(awk -v a="$a" -v b="$b" 'BEGIN { d = (a - b) / (a > b ? a : b); if (d < 0) d = -d; print (a > 0 && d <= 0.1) ? 1 : 0 }')
  echo "$key: $a vs $b: $([ "$ok" = 1 ] && echo ok || echo FAIL)"
  [ "$ok" = 1 ] || fail=1
done
exit $fail
