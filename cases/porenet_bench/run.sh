#!/usr/bin/env bash
# porenet per-coupling-step benchmark: random packs of 1e3 .. 1e6 disks,
# four solver set-ups: CG + BoomerAMG (the default), CG preconditioned by
# a CHOLMOD Cholesky factor reused while reuse pays (as YADE's PFV reuses
# its factor), the same factor followed by rank updates where the matrix
# moved far from it (-porenet_factor_updates), and a fresh CHOLMOD
# factorisation every step. Packs are generated once into
# cases/porenet_bench/packs/ (the 1e6 pack takes several minutes).
# Grains drift at constant random velocities (up to 1e-4 mean radii per
# step); pass -bench_motion jitter in BENCH_OPTIONS for a fresh random
# displacement every step instead.
#   cases/porenet_bench/run.sh [sizes...]      default: 1000 10000 100000 1000000
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/setup.sh" >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bin=$top/build
sizes=${*:-1000 10000 100000 1000000}
mkdir -p "$here/packs"
echo "time per pore per coupling step in microseconds (us/pore); build = triangulation + first steady solve (s); one core"
echo "| disks | pores | motion | solver | build s | update | geometry | assemble | solve | KSP its | forces | step total | max RSS MB |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in $sizes; do
  pack=$here/packs/random_$n.txt
  [ -f "$pack" ] || "$bin/porenet/porenet" gen random -gen_n "$n" -gen_phi 0.75 -gen_seed 1 -gen_out "$pack" >/dev/null
  "$bin/cases/porenet_bench/porenet_bench" -bench_pack "$pack" -bench_label cg+amg ${BENCH_OPTIONS:-}
  "$bin/cases/porenet_bench/porenet_bench" -bench_pack "$pack" -bench_label cg+chol ${BENCH_OPTIONS:-} \
    -pc_type cholesky -pc_factor_mat_solver_type cholmod
  "$bin/cases/porenet_bench/porenet_bench" -bench_pack "$pack" -bench_label cg+follow ${BENCH_OPTIONS:-} \
    -porenet_factor_updates
  "$bin/cases/porenet_bench/porenet_bench" -bench_pack "$pack" -bench_label cholmod ${BENCH_OPTIONS:-} \
    -ksp_type preonly -pc_type cholesky -pc_factor_mat_solver_type cholmod
done
