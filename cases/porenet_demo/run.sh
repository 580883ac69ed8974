#!/usr/bin/env bash
# The default case as a picture: a 2000-disk random pack, steady flow
# across y under a unit pressure drop, drawn from the HDF5 output.
#   cases/porenet_demo/run.sh [porenet demo options]   -> cases/porenet_demo/out/
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/setup.sh" >/dev/null
mkdir -p "$here/out"
"$top/build/porenet/porenet" demo -porenet_out "$here/out/network.h5" "$@"
/usr/bin/python3 "$here/plot_network.py" "$here/out/network.h5" "$here/out/network.png"
