#!/usr/bin/env bash
# Terzaghi consolidation of the bonded sample: degree of consolidation
# against the time factor and pressure profiles, DEM-coupled (dots) against
# Terzaghi's solution with the DEM's measured K_v and alpha and the
# network's k and n (lines), for the random sample (case.opts) and the
# lattice (lattice.opts), side by side on the two cores.
#   cases/terzaghi/run.sh [dempore options]  -> cases/terzaghi/out/{random,lattice}/
source "$(dirname "$0")/../dempore_case.sh"
mkdir -p "$out/random" "$out/lattice"
"$dempore" -options_file "$here/case.opts" -dempore_out "$out/random" "$@" >"$out/random/run.log" 2>&1 &
random=$!
"$dempore" -options_file "$here/case.opts" -options_file "$here/lattice.opts" -dempore_out "$out/lattice" "$@" | tee "$out/lattice/run.log"
wait $random || { echo "random sample: failed, see $out/random/run.log" >&2; exit 1; }
grep '^terzaghi: max' "$out/random/run.log" | sed 's/^/random sample: /'
/usr/bin/python3 "$here/plot.py" "$out"
