# Sourced by the dempore case scripts: builds (through setup.sh), sets the
# MPI environment and defines
#   here  the case's folder        top  the repository
#   out   the output folder ($OUT, default $here/out), created
#   dempore                        the executable
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/setup.sh" >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=${OUT:-$here/out}
mkdir -p "$out"
dempore="$top/build/coupler/dempore"
