#!/usr/bin/env bash
# A run continued from a checkpoint repeats the unbroken run: the gas-fracture
# case (cases/gas_fracture) for 60000 scene steps with a checkpoint every
# 20000, then continued from its first checkpoint in a copy of its directory;
# every frame (grains, pore pressures, bond states), the gas series and the
# measured figures must be identical to the last bit (measured: they are, on
# 1 and 2 ranks). And restarts that cannot work say why.
set -eu
dempore=$1 ranks=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
opts=(-options_file "$(dirname "$0")/../../cases/gas_fracture/case.opts" -coupler_steps 60000)
run() { mpirun -np "$ranks" "$dempore" "${opts[@]}" "$@"; }
run -dempore_out "$tmp/a" -dempore_checkpoint 20000 >"$tmp/a.log" 2>&1
cp -r "$tmp/a" "$tmp/b"
first=$(ls "$tmp"/b/checkpoint_*.h5 | head -1)
echo "continuing from $(basename "$first")"
run -dempore_out "$tmp/b" -dempore_restart "$first" >"$tmp/b.log" 2>&1
grep '^axis_angle_deg=' "$tmp/a.log" | sed 's/^/unbroken:  /'
grep '^axis_angle_deg=' "$tmp/b.log" | sed 's/^/continued: /'
fail=0
[ "$(grep '^axis_angle_deg=' "$tmp/a.log")" = "$(grep '^axis_angle_deg=' "$tmp/b.log")" ] || { echo "FAIL: figures differ"; fail=1; }
cmp "$tmp/a/gas_series.csv" "$tmp/b/gas_series.csv" || { echo "FAIL: gas series differ"; fail=1; }
/usr/bin/python3 - "$tmp/a/dempore.h5" "$tmp/b/dempore.h5" <<'PY' || fail=1
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert sorted(a["frames"]) == sorted(b["frames"]), "frame lists differ"
bad = 0
for f in sorted(a["frames"]):
    for d in a["frames"][f]:
        same = np.array_equal(a["frames"][f][d][()], b["frames"][f][d][()])
        bad += not same
        if not same: print(f"FAIL: frame {f} {d} differs")
print(f"{len(a['frames'])} frames compared: {'identical' if not bad else 'DIFFERENT'}")
sys.exit(1 if bad else 0)
PY
# a checkpoint of other options, and a missing one, are refused clearly
expect() { # expect MESSAGE ARGS...: the run fails and says MESSAGE
  local msg=$1; shift
  if run "$@" >"$tmp/e.log" 2>&1; then echo "FAIL: $* ran"; fail=1
  elif grep -q "$msg" "$tmp/e.log"; then echo "refused as expected: $msg"
  else echo "FAIL: $* without '$msg':"; tail -5 "$tmp/e.log"; fail=1; fi
}
expect "restart with the options of the run that wrote it" -dempore_out "$tmp/b" -dempore_restart "$first" -dem_grains 300
expect "cannot read LIGGGHTS's restart file" -dempore_out "$tmp/b" -dempore_restart "$tmp/b/none.h5"
expect "cannot be checkpointed or restarted" -dempore_scene terzaghi -dempore_out "$tmp/c" -dempore_checkpoint 20000
exit $fail
