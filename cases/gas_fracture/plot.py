"""Figure 4 style picture of a dempore gas-injection run: grains (grey),
broken bonds (red), gas-invaded pores (green dots), at several frames."""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle
import numpy as np


def draw_frame(ax, f, name, scale=1e3):
    """Grains, broken bonds and gas pores of frame `name` of dempore.h5 `f`
    on `ax`, lengths times `scale` (mm by default)."""
    r = f["grains/radius"][:] * scale
    pairs = f["bonds/grains"][:] if "bonds/grains" in f else np.zeros((0, 2), int)
    g = f["frames"][name]
    xy = g["grain_xy"][:] * scale
    ax.add_collection(PatchCollection([Circle(c, rr) for c, rr in zip(xy, r)], facecolor="0.85", edgecolor="0.5", linewidths=0.2))
    if len(pairs):
        broken = g["bond_intact"][:] == 0
        ax.add_collection(LineCollection(xy[pairs[broken]], colors="red", linewidths=1.2))
    if "pore_gas" in g:
        gas = g["pore_gas"][:] == 1
        pxy = g["pore_xy"][:] * scale
        ax.plot(pxy[gas, 0], pxy[gas, 1], "o", color="green", ms=3)
    ax.set_aspect("equal")
    ax.autoscale_view()
    return g


def scene_result(run_dir):
    """The key=value pairs of the scene's last line in run_dir/run.log (as
    strings), or None if the run ended without one."""
    last = [l for l in open(f"{run_dir}/run.log") if l.startswith("axis_angle_deg=")]
    return dict(item.split("=") for item in last[-1].split()) if last else None


def save_figure(fig, title, png, dpi=130):
    """Title, lay out, write and name the figure."""
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=dpi)
    print(f"wrote {png}")


def main(out, png):
    f = h5py.File(f"{out}/dempore.h5", "r")
    frames = sorted(f["frames"])
    pick = [frames[int(round(i))] for i in np.linspace(1, len(frames) - 1, 3)]
    fig, axes = plt.subplots(1, len(pick), figsize=(4 * len(pick), 6))
    for ax, name in zip(np.atleast_1d(axes), pick):
        g = draw_frame(ax, f, name)
        ax.set_title(f"t = {g.attrs['time_s']:.3g} s, {int(g.attrs['broken_bonds'])} broken bonds", fontsize=9)
        ax.set_xlabel("x (mm)")
    np.atleast_1d(axes)[0].set_ylabel("y (mm)")
    save_figure(fig, "grains grey, broken bonds red, gas-invaded pores green", png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
