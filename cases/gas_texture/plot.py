"""Tables and figure of cases/gas_texture: the bond-strength sweep, and the
layered sample against the uniform one, with the invaded pores and broken
bonds counted per layer (fine: grains smaller than the coarse layer's
smallest)."""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gas_fracture"))
from plot import draw_frame, save_figure, scene_result  # noqa: E402

out, strengths = sys.argv[1], sys.argv[2:]


keys = ["p_g_kPa", "invaded_pores", "broken_bonds", "bonds_per_pore", "bond_opened_fraction", "axis_angle_deg", "aspect_ratio", "breakthrough"]
print(f"{'bond strength (kPa)':>20} " + " ".join(f"{k:>14}" for k in keys))
for t in strengths:
    kv = scene_result(f"{out}/bond{t}")
    if kv is None:
        print(f"{float(t) / 1e3:20g} failed (see {out}/bond{t}/run.log)")
        continue
    series = np.genfromtxt(f"{out}/bond{t}/gas_series.csv", delimiter=",", names=True)
    kv["p_g_kPa"] = np.max(series["p_gas"]) / 1e3  # the largest gas pressure reached
    print(f"{float(t) / 1e3:20g} " + " ".join(f"{float(kv[k]):14.4g}" for k in keys))

print(f"\n{'sample':>10} {'invaded':>8} {'in fine':>8} {'broken':>7} {'in fine':>8} {'breakthrough':>12}")
fig, axes = plt.subplots(1, 2, figsize=(9, 7))
for ax, tag in zip(axes, ("uniform", "layered")):
    kv = scene_result(f"{out}/{tag}")
    if kv is None:
        print(f"{tag:>10} failed (see {out}/{tag}/run.log)")
        continue
    f = h5py.File(f"{out}/{tag}/dempore.h5", "r")
    r = f["grains/radius"][:]
    fine = r < 0.99 * 6.4e-5
    g = f["frames"][sorted(f["frames"])[-1]]
    y_interface = f["frames"][sorted(f["frames"])[0]]["grain_xy"][:, 1][fine].min() if fine.any() else np.inf
    gas = g["pore_gas"][:] == 1
    pore_fine = g["pore_xy"][:, 1] > y_interface
    pairs = f["bonds/grains"][:]
    broken = g["bond_intact"][:] == 0
    broken0 = f["frames"][sorted(f["frames"])[0]]["bond_intact"][:] == 0
    new = broken & ~broken0
    bond_fine = fine[pairs[:, 0]] | fine[pairs[:, 1]]
    print(f"{tag:>10} {int(gas.sum()):8d} {int((gas & pore_fine).sum()):8d} {int(new.sum()):7d} {int((new & bond_fine).sum()):8d} {kv['breakthrough']:>12}")
    draw_frame(ax, f, sorted(f["frames"])[-1])
    if np.isfinite(y_interface):
        ax.axhline(y_interface * 1e3, color="tab:blue", lw=0.8, ls="--")
    ax.set_title(f"{tag}: {int(gas.sum())} gas pores, {int(new.sum())} bonds broken", fontsize=9)
    ax.set_xlabel("x (mm)")
axes[0].set_ylabel("y (mm)")
save_figure(fig, "gas in coarse grains (160 um) under a fine layer (40 um, above the dashed line)", f"{out}/layered.png")
