"""Table and figure of cases/gas_stress: shape measures per run and per
stress state, and the directions from the injector to the invaded pores
(their orientation tensor per run, and of all runs of a state together)."""
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gas_fracture"))
from plot import draw_frame, save_figure, scene_result  # noqa: E402

out, seeds = sys.argv[1], sys.argv[2:]
states = (("5e4", "sigma_h = sigma_v / 2"), ("1e5", "sigma_h = sigma_v"))
keys = ["axis_angle_deg", "aspect_ratio", "branches", "broken_bonds", "invaded_pores", "breakthrough"]


def orientation(f, log):
    """Unit vectors from the injector to the invaded pores (last frame) and
    the eigenvalue ratio (small / large) of their orientation tensor."""
    m = re.search(r"injector pore \d+ at \(([-\d.e+]+), ([-\d.e+]+)\) mm", log)
    c = np.array([float(m.group(1)), float(m.group(2))]) * 1e-3
    g = f["frames"][sorted(f["frames"])[-1]]
    v = g["pore_xy"][:][g["pore_gas"][:] == 1] - c
    v = v[np.hypot(v[:, 0], v[:, 1]) > 0]
    n = v / np.hypot(v[:, 0], v[:, 1])[:, None]
    w = np.linalg.eigvalsh(n.T @ n / len(n))
    return n, w[0] / w[1]


print(f"{'state':>22} {'seed':>4} " + " ".join(f"{k:>14}" for k in keys) + f" {'eig_ratio':>10}")
fig = plt.figure(figsize=(4 * len(seeds) + 4, 9))
for row, (sh, label) in enumerate(states):
    means, dirs = [], []
    for col, seed in enumerate(seeds):
        o = f"{out}/sh{sh}_s{seed}"
        log = open(f"{o}/run.log").read()
        kv = scene_result(o)
        if kv is None:
            print(f"{label:>22} {seed:>4} failed (see {o}/run.log)")
            continue
        f = h5py.File(f"{o}/dempore.h5", "r")
        n, ratio = orientation(f, log)
        dirs.append(n)
        vals = [float(kv[k]) for k in keys] + [ratio]
        means.append(vals)
        print(f"{label:>22} {seed:>4} " + " ".join(f"{v:14.4g}" for v in vals))
        ax = fig.add_subplot(2, len(seeds) + 1, row * (len(seeds) + 1) + col + 1)
        draw_frame(ax, f, sorted(f["frames"])[-1])
        ax.set_title(f"{label}, seed {seed}", fontsize=9)
    if means:
        n = np.vstack(dirs)
        w = np.linalg.eigvalsh(n.T @ n / len(n))
        print(f"{label + ' mean':>22} {'':>4} " + " ".join(f"{v:14.4g}" for v in np.mean(means, axis=0)))
        print(f"{label:>22}: eigenvalue ratio of the orientation tensor of all runs' directions together {w[0] / w[1]:.3f}")
        ax = fig.add_subplot(2, len(seeds) + 1, row * (len(seeds) + 1) + len(seeds) + 1, projection="polar")
        ang = np.arctan2(n[:, 1], n[:, 0])
        ax.hist(np.concatenate([ang, ang + np.pi]), bins=24, color="green", alpha=0.7)  # axial data: both senses
        ax.set_yticklabels([])
        ax.set_title(f"directions from the injector, all runs\neigenvalue ratio {w[0] / w[1]:.2f}", fontsize=9, pad=18)
save_figure(fig, "gas injection under anisotropic and isotropic stress (broken bonds red, gas green)", f"{out}/stress_states.png", dpi=120)
