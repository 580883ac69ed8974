#!/usr/bin/env bash
# Stiff brine (K_f = 2.2 GPa) at a coupling interval of 1000 DEM steps with
# the undrained split: the run that loses a grain without it (lost_grain.sh)
# must finish and reproduce the same sample coupled every 10 DEM steps
# without the split: outflow and pressure-profile errors against 1D
# diffusion within 0.05 of that run's, and pore pressures within its range
# widened by 0.1 p_in (measured with 4 Gauss-Seidel sweeps per step: 0.051
# against 0.072, 0.053 against 0.061, [-1233, 9840] against [-704, 9841]
# Pa). The inflow is not compared: the sweeps lag at the inlet, where pores
# drain in less than a DEM step (0.153 against 0.111).
set -u
dempore=$1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
opts=(-dem_grains 200 -dem_youngs 1e8 -porenet_viscosity 0.5 -coupler_steps 300000 -coupler_report 10000 -dem_drained_tol 0.05)
"$dempore" "${opts[@]}" -dempore_out "$tmp/ref" -coupler_interval 10 >"$tmp/ref.log" 2>&1 || { echo "FAIL: the reference run failed"; exit 1; }
"$dempore" "${opts[@]}" -dempore_out "$tmp/split" -coupler_interval 1000 -coupler_undrained_split >"$tmp/split.log" 2>&1
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: exit $rc: $(grep -m1 -A1 'Error Message' "$tmp/split.log" | tail -1)"; exit 1; }
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py
d = sys.argv[1]
p_in = 1e4  # the scene's default step, 0.1 sigma_v
def result(name):
    last = [l for l in open(f"{d}/{name}.log") if l.startswith("k=")][-1]
    v = {k: float(x) for k, x in (kv.split("=") for kv in last.split())}
    lo = hi = 0.0
    with h5py.File(f"{d}/{name}/dempore.h5", "r") as f:
        for g in f["frames"].values():
            if "pore_pressure" in g:
                p = g["pore_pressure"][()]
                lo, hi = min(lo, p.min()), max(hi, p.max())
    print(f"{name:6s}: err_qout {v['err_qout']:.4f}  err_p {v['err_p']:.4f}  err_qin {v['err_qin']:.4f}  pressures [{lo:.5g}, {hi:.5g}] Pa")
    return v, lo, hi
(r, rlo, rhi), (s, slo, shi) = result("ref"), result("split")
ok = abs(s["err_qout"] - r["err_qout"]) <= 0.05 and abs(s["err_p"] - r["err_p"]) <= 0.05 and slo >= rlo - 0.1 * p_in and shi <= rhi + 0.1 * p_in
print("ok" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
