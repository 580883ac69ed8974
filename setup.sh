#!/usr/bin/env bash
# Installs the Debian packages this project uses (only those missing),
# configures and builds into build/, then runs what was asked:
#   ./setup.sh          install and build
#   ./setup.sh run      ... and run the main job on the built-in default case:
#                       gas injected into a bonded, brine-saturated sample
#                       (cases/gas_fracture), a picture and an HDF5 file
#   ./setup.sh test     ... and run the default ctest suite (all but the
#                       tests labelled long; run those with ctest -L long)
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake pkg-config
  petsc-dev libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
  libgsl-dev libqhull-dev libcmocka-dev libpng-dev libsuitesparse-dev
  libliggghts-dev g++
  python3-numpy python3-matplotlib python3-h5py
  # GNU time (/usr/bin/time): wall time and peak memory in the pqs benchmark
  # and sweep scripts; not in a minimal Debian
  time
  # the BLAS behind PETSc's CHOLMOD factor: the reference BLAS Debian
  # installs by default made its triangular solves and factorisation the
  # bulk of a coupling step; serial, since MPI ranks already share the cores
  libopenblas0-serial
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update
  $sudo apt-get install -y "${missing[@]}"
fi

# OpenMPI refuses to start as root without these; CI runs as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

# Case scripts call this script too; runs started side by side take turns
# at the build instead of configuring one tree at once.
mkdir -p build
exec 9>build/.setup.lock
flock 9
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)"
flock -u 9

case "${1:-}" in
  "") ;;
  run)  shift; exec cases/gas_fracture/run.sh "$@" ;;
  test) shift; cd build && exec ctest --output-on-failure -j "$(nproc)" -LE long "$@" ;;
  *) echo "setup: unknown command '$1' (expected: run, test)" >&2; exit 2 ;;
esac
