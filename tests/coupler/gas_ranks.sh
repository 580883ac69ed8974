#!/usr/bin/env bash
# mpirun -np 1 and -np 2 invade the same pores in the gas-fracture case
# (cases/gas_fracture): the gas pores of the last frame must be the same
# set. (Before the bond states were synchronised at every coupling, rank 0
# gated the network on stale states of bonds only rank 1 held, and 2 ranks
# invaded 46 pores against 40.)
set -eu
dempore=$1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
opts=$(dirname "$0")/../../cases/gas_fracture/case.opts
for np in 1 2; do
  mpirun -np $np "$dempore" -options_file "$opts" -dempore_out "$tmp/np$np" >"$tmp/np$np.log" 2>&1
  grep '^axis_angle_deg=' "$tmp/np$np.log" | sed "s/^/np $np: /"
done
/usr/bin/python3 - "$tmp" <<'PY'
import sys
import h5py
import numpy as np
a = h5py.File(f"{sys.argv[1]}/np1/dempore.h5", "r")
b = h5py.File(f"{sys.argv[1]}/np2/dempore.h5", "r")
fa, fb = a["frames"][sorted(a["frames"])[-1]], b["frames"][sorted(b["frames"])[-1]]
ga, gb = fa["pore_gas"][:], fb["pore_gas"][:]
same = ga.shape == gb.shape and bool(np.all(ga == gb))
print(f"gas pores: {int((ga == 1).sum())} on 1 rank, {int((gb == 1).sum())} on 2 ranks, {'the same set' if same else 'DIFFERENT'}")
sys.exit(0 if same else 1)
PY
