#!/usr/bin/env bash
# mpirun -np 1 and -np 2 give the same grains and pressures after a fixed
# number of steps (prepare, drained test, 2e4 steps of the uniaxial flow
# scene). Not bit for bit: the ranks sum contact forces in another order,
# and a granular pack amplifies round-off, most of all in grains held by
# fewer than three contacts (in 2D not held at all: a two-contact grain
# drifted by 5e-3 r, already in the compaction). Measured: the grains with
# three contacts or more within 5.7e-4 r, pressures within 8.4e-6 p_in
# after 4.23e5 steps; the test allows 1e-3 r for those grains and 1e-3
# p_in.
set -eu
dempore=$1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
opts="-dem_grains 200 -dem_youngs 1e8 -coupler_steps 20000 -coupler_report 10000 -porenet_viscosity 0.5 -dem_drained_tol 0.05"
mpirun -np 1 "$dempore" $opts -dempore_out "$tmp/np1" >"$tmp/np1.log" 2>&1
mpirun -np 2 "$dempore" $opts -dempore_out "$tmp/np2" >"$tmp/np2.log" 2>&1
/usr/bin/python3 - "$tmp" <<'PY'
import sys
import h5py
import numpy as np
a = h5py.File(f"{sys.argv[1]}/np1/dempore.h5", "r")
b = h5py.File(f"{sys.argv[1]}/np2/dempore.h5", "r")
r = a["grains/radius"][:]
last = sorted(a["frames"])[-1]
fa, fb = a["frames"][last], b["frames"][last]
xa = fa["grain_xy"][:]
gap = np.hypot(*(xa[:, None, :] - xa[None, :, :]).transpose(2, 0, 1)) - r[:, None] - r[None, :]
np.fill_diagonal(gap, np.inf)
held = (gap < 0).sum(axis=1) >= 3
dx = np.max(np.abs(xa - fb["grain_xy"][:]).max(axis=1)[held] / r[held])
pa, pb = fa["pore_pressure"][:], fb["pore_pressure"][:]
assert pa.shape == pb.shape, f"pore counts differ: {pa.shape} vs {pb.shape}"
dp = np.abs(pa - pb).max() / 1e4
print(f"np 1 vs np 2 after {int(fa.attrs['dem_step'])} steps: max |dx| / r = {dx:.3g} over the {int(held.sum())} grains with 3 contacts or more, max |dp| / p_in = {dp:.3g}")
sys.exit(0 if dx < 1e-3 and dp < 1e-3 else 1)
PY
