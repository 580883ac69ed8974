#!/usr/bin/env bash
# dempore cost against size: for each sample size, prepare the sample, hold
# it with the flow on for STEPS DEM steps at -coupler_interval 10, and
# split the time with the PETSc log events (DESIGN 8): DEM step (LIGGGHTS
# plus the per-step callback), the per-step bonds and walls, and the
# coupling step's stages (update, geometry, assembly, solve, forces). The
# network's first build (DpNetworkSetUp: triangulation, pattern, geometry
# and forces, no solve) is printed on its own in seconds and is not in the
# coupling's mean; the stage columns are the events' totals over the
# coupling steps, so geometry and forces include the first build's call
# (and forces the flow start's), one more than the couplings; `retri`
# counts the triangulations after the first.
#   SIZES="1000 10000" STEPS=2000 cases/dempore_bench/run.sh [dempore options]
source "$(dirname "$0")/../dempore_case.sh"
steps=${STEPS:-2000}
printf "%8s %9s %5s %11s %11s %12s %11s %9s %9s %9s %9s %9s\n" grains "build s" retri "DEM us/st" "bonds us/st" "couple ms" "us/grain" update geometry assemble solve forces
for n in ${SIZES:-1000 10000}; do
  o="$out/n$n"
  mkdir -p "$o"
  "$dempore" -dempore_scene hold -dem_grains "$n" -dem_youngs 1e8 -coupler_interval 10 -coupler_steps "$steps" \
    -coupler_report "$steps" -dempore_out "$o" -log_view "$@" >"$o/run.log" 2>&1
  # Event lines: name count ratio time ...; the scene's steps are the last
  # `steps` of DpBondsWalls' count, the coupling steps DpCouple's.
  awk -v n="$n" -v steps="$steps" '
    $1 == "DpBondsWalls" { bw = $4; bwc = $2 }
    $1 == "DpCouple"     { cp = $4; cpc = $2 }
    $1 == "PnUpdate"     { up = $4 } $1 == "PnGeometry" { ge = $4 } $1 == "PnAssemble" { as = $4 }
    $1 == "PnSolve"      { so = $4 } $1 == "PnForces" { fo = $4 } $1 == "DpNetworkSetUp" { tr = $4 } $1 == "PnTriangulate" { retri = $2 - 1 }
    /Loop time of/       { loop = $4; lsteps = $9 }
    END {
      printf "%8d %9.3f %5d %11.2f %11.2f %12.3f %11.3f %9.3f %9.3f %9.3f %9.3f %9.3f\n", n, tr, retri, 1e6 * loop / lsteps, 1e6 * bw / bwc, 1e3 * cp / cpc,
        1e6 * cp / cpc / n, 1e3 * up / cpc, 1e3 * ge / cpc, 1e3 * as / cpc, 1e3 * so / cpc, 1e3 * fo / cpc
    }' "$o/run.log" "$o/liggghts.log"
done
echo "(stage columns: ms per coupling step; DEM us/st: LIGGGHTS loop time per step of the last run, callback included)"
