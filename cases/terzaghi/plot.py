"""Terzaghi consolidation from dempore's terzaghi CSV files of the random
sample (OUT/random) and the lattice (OUT/lattice): OUT/terzaghi_U.png
(both samples against the theory) and OUT/terzaghi_profiles.png (one panel
each)."""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out = sys.argv[1]
samples = [("random", "random sample (r 0.4-0.6 mm)", "C1"), ("lattice", "triangular lattice (r 0.5 mm)", "C2")]
M = ((2 * np.arange(0, 400) + 1) * np.pi / 2)[:, None]


def load(name):
    with open(f"{out}/{name}/terzaghi_series.csv") as f:
        header = f.readline().lstrip("# ").strip()
    p0 = float(re.search(r"p0 ([0-9.eE+-]+)", header).group(1))
    s = np.genfromtxt(f"{out}/{name}/terzaghi_series.csv", delimiter=",", names=True, skip_header=1)
    p = np.genfromtxt(f"{out}/{name}/terzaghi_profile.csv", delimiter=",", names=True)
    return header, p0, s, p


data = {name: load(name) for name, _, _ in samples}

fig, ax = plt.subplots(figsize=(6.0, 4.4))
T = np.logspace(-3, 0.5, 200)
ax.semilogx(T, 1 - np.sum(2 / M**2 * np.exp(-M**2 * T), axis=0), "-", color="C0", label="Terzaghi")
for name, label, color in samples:
    s = data[name][2]
    ax.semilogx(s["T"], s["U"], "o", ms=3, color=color, label=f"DEM-coupled settlement, {label}")
ax.invert_yaxis()
ax.set_xlabel("time factor T$_v$ = c$_v$ t / H$^2$ (c$_v$ predicted from each sample's K$_v$, k, n)")
ax.set_ylabel("degree of consolidation U")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(f"{out}/terzaghi_U.png", dpi=150)

fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.6), sharey=True)
zz = np.linspace(0, 1, 101)
for ax, (name, label, _) in zip(axes, samples):
    _, p0, _, p = data[name]
    times = np.unique(p["T"])
    for i, Tv in enumerate(times[np.searchsorted(times, [0.02, 0.05, 0.1, 0.2, 0.5]).clip(0, len(times) - 1)]):
        sel = p["T"] == Tv
        ax.plot(p["p"][sel] / 1e3, p["depth"][sel], "o", color=f"C{i}")
        th = p0 * np.sum(2 / M * np.sin(M * zz) * np.exp(-M**2 * Tv), axis=0)
        ax.plot(th / 1e3, zz, "-", color=f"C{i}", label=f"T$_v$ = {Tv:.2f}")
    ax.set_title(label, fontsize=9)
    ax.set_xlabel("excess pore pressure (kPa)")
axes[0].invert_yaxis()
axes[0].set_ylabel("depth / H (drained top at 0)")
axes[0].legend(fontsize=8)
fig.suptitle("dots: DEM-coupled layer means; lines: Terzaghi", fontsize=9)
fig.tight_layout()
fig.savefig(f"{out}/terzaghi_profiles.png", dpi=150)
print(f"wrote {out}/terzaghi_U.png and {out}/terzaghi_profiles.png")
