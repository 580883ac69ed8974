#!/usr/bin/env bash
# usage: restart.sh DEMPORE RANKS CHECKPOINT_STEPS OPTIONS...
# A run continued from a checkpoint repeats the unbroken run: the scene of
# OPTIONS with a checkpoint every CHECKPOINT_STEPS, then continued from its
# first checkpoint in a copy of its directory; every frame (grains, pore
# pressures, bond states), every CSV series and the measured figures (the
# last line) must be identical to the last bit (measured: they are, for the
# gas-injection scene on 1 and 2 ranks and for uniaxial-flow). And restarts
# that cannot work say why.
set -eu
dempore=$1 ranks=$2 every=$3
shift 3
opts=("$@")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { mpirun -np "$ranks" "$dempore" "${opts[@]}" "$@"; }
run -dempore_out "$tmp/a" -dempore_checkpoint "$every" >"$tmp/a.log" 2>&1
cp -r "$tmp/a" "$tmp/b"
first=$(ls "$tmp"/b/checkpoint_*.h5 | head -1)
echo "continuing from $(basename "$first")"
run -dempore_out "$tmp/b" -dempore_restart "$first" >"$tmp/b.log" 2>&1
figures() { grep -v '^dempore: wrote' "$1" | tail -1; }
echo "unbroken:  $(figures "$tmp/a.log")"
echo "continued: $(figures "$tmp/b.log")"
fail=0
[ "$(figures "$tmp/a.log")" = "$(figures "$tmp/b.log")" ] || { echo "FAIL: figures differ"; fail=1; }
for f in "$tmp"/a/*.csv; do
  if cmp "$f" "$tmp/b/$(basename "$f")"; then echo "$(basename "$f") identical"; else echo "FAIL: $(basename "$f") differs"; fail=1; fi
done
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
exit $fail
