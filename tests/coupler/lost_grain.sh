#!/usr/bin/env bash
# A run that goes wrong ends with a clear message and a readable output
# file: stiff brine with the pore forces held for 1000 DEM steps (longer
# than the sample's undrained response) pushes a grain through the base;
# dempore must say which grain left through which wall, exit non-zero
# without a signal, and leave dempore.h5 with its frames readable.
set -u
dempore=$1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$dempore" -dempore_out "$tmp" -dem_grains 200 -dem_youngs 1e8 -porenet_viscosity 0.5 -coupler_interval 1000 -coupler_steps 100000 \
  -coupler_report 5000 -dem_drained_tol 0.05 >"$tmp/log" 2>&1
rc=$?
msg=$(grep -m1 'went through the' "$tmp/log" | sed 's/^\[0\]PETSC ERROR: //')
echo "exit $rc: $msg"
[ $rc -ne 0 ] && [ $rc -lt 128 ] && [ -n "$msg" ] || exit 1
/usr/bin/python3 -c "
import sys, h5py
f = h5py.File('$tmp/dempore.h5', 'r')
frames = sorted(f['frames'])
last = f['frames'][frames[-1]]
print(f'{len(frames)} frames readable; last at step {int(last.attrs[\"dem_step\"])}, {last[\"grain_xy\"].shape[0]} grains')
sys.exit(0 if len(frames) >= 2 and last['grain_xy'].shape[0] == 200 else 1)
"
