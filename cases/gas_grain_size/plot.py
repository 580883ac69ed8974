"""Table and figures of cases/gas_grain_size: the three order parameters of
the mode of invasion against the mean grain diameter, with the crossover
estimated from N = p_e / sigma_h = 1 (p_e = 4 gamma / (beta d), the
capillary entry between touching grains), and the two end members."""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gas_fracture"))
from plot import draw_frame, save_figure, scene_result  # noqa: E402

GAMMA, BETA, SIGMA_H = 0.072, 0.1, 5e4  # case.opts and porenet's defaults
out, diameters = sys.argv[1], [float(d) for d in sys.argv[2:]]
keys = ["bonds_per_pore", "displacement_over_d", "bond_opened_fraction", "invaded_pores", "broken_bonds", "breakthrough"]
rows = []
for d in diameters:
    tag = f"d{sys.argv[2 + diameters.index(d)]}"
    kv = scene_result(f"{out}/{tag}")
    if kv is None:
        print(f"d = {d:g} um: no result (see {out}/{tag}/run.log)")
        continue
    pe = 4 * GAMMA / (BETA * d * 1e-6)
    rows.append((d, tag, pe, pe / SIGMA_H, *[float(kv[k]) for k in keys]))
d_star = 4 * GAMMA / (BETA * SIGMA_H) * 1e6
print(f"{'d_um':>6} {'p_e_kPa':>8} {'N':>7} {'bonds/pore':>10} {'disp/d':>8} {'bond_opened':>11} {'invaded':>7} {'broken':>6} {'breakthrough':>12}")
for d, tag, pe, N, bpp, disp, frac, inv, br, bt in rows:
    print(f"{d:6g} {pe / 1e3:8.2f} {N:7.3f} {bpp:10.3f} {disp:8.4f} {frac:11.3f} {int(inv):7d} {int(br):6d} {int(bt):12d}")
print(f"crossover estimate: N = p_e / sigma_h = 4 gamma / (beta d sigma_h) = 1 at d* = {d_star:.3g} um")

fig, axes = plt.subplots(1, 3, figsize=(13, 4))
D = np.array([r[0] for r in rows])
for ax, col, label in zip(axes, (4, 5, 6), ("broken bonds per invaded pore", "mean grain displacement / d", "gas throats opened by a broken bond")):
    ax.semilogx(D, [r[col] for r in rows], "o-", color="k")
    ax.axvline(d_star, color="tab:blue", ls="--", lw=1)
    ax.set_xlabel("mean grain diameter d (um)")
    ax.set_title(label, fontsize=10)
    top = ax.secondary_xaxis("top", functions=(lambda x: 4 * GAMMA / (BETA * np.maximum(x, 1e-9) * 1e-6) / SIGMA_H, lambda n: 4 * GAMMA / (BETA * np.maximum(n, 1e-9) * SIGMA_H) * 1e6))
    top.set_xlabel("N = p_e / sigma_h", fontsize=8)
save_figure(fig, f"mode of gas invasion against grain size (dashed: N = 1, d* = {d_star:.3g} um)", f"{out}/order_parameters.png")

if len(rows) >= 2:
    fig, axes = plt.subplots(1, 2, figsize=(9, 6))
    for ax, row in zip(axes, (rows[0], rows[-1])):
        f = h5py.File(f"{out}/{row[1]}/dempore.h5", "r")
        draw_frame(ax, f, sorted(f["frames"])[-1], scale=1 / (row[0] * 1e-6))
        ax.set_title(f"d = {row[0]:g} um: {int(row[7])} pores invaded, {int(row[8])} bonds broken", fontsize=9)
        ax.set_xlabel("x / d")
    axes[0].set_ylabel("y / d")
    save_figure(fig, "fine grains fracture, coarse grains are invaded by capillarity (broken bonds red, gas green)", f"{out}/end_members.png")
