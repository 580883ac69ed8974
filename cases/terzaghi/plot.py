"""Terzaghi consolidation from dempore's terzaghi CSV files."""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out = sys.argv[1]
with open(f"{out}/terzaghi_series.csv") as f:
    header = f.readline().lstrip("# ").strip()
p0 = float(re.search(r"p0 ([0-9.eE+-]+)", header).group(1))
s = np.genfromtxt(f"{out}/terzaghi_series.csv", delimiter=",", names=True, skip_header=1)
p = np.genfromtxt(f"{out}/terzaghi_profile.csv", delimiter=",", names=True)

fig, ax = plt.subplots(figsize=(6.0, 4.2))
T = np.logspace(-3, 0.5, 200)
m = np.arange(0, 400)[:, None]
M = (2 * m + 1) * np.pi / 2
ax.semilogx(T, 1 - np.sum(2 / M**2 * np.exp(-M**2 * T), axis=0), "-", color="C0", label="Terzaghi")
ax.semilogx(s["T"], s["U"], "o", ms=3, color="C1", label="DEM-coupled (settlement)")
ax.invert_yaxis()
ax.set_xlabel("time factor T$_v$ = c$_v$ t / H$^2$")
ax.set_ylabel("degree of consolidation U")
ax.legend(fontsize=8)
fig.text(0.01, 0.005, header, fontsize=5)
fig.tight_layout()
fig.savefig(f"{out}/terzaghi_U.png", dpi=150)

fig, ax = plt.subplots(figsize=(5.2, 4.6))
times = np.unique(p["T"])
zz = np.linspace(0, 1, 101)
for i, Tv in enumerate(times[np.searchsorted(times, [0.02, 0.05, 0.1, 0.2, 0.5]).clip(0, len(times) - 1)]):
    sel = p["T"] == Tv
    ax.plot(p["p"][sel] / 1e3, p["depth"][sel], "o", color=f"C{i}")
    th = p0 * np.sum(2 / M * np.sin(M * zz) * np.exp(-M**2 * Tv), axis=0)
    ax.plot(th / 1e3, zz, "-", color=f"C{i}", label=f"T$_v$ = {Tv:.2f}")
ax.invert_yaxis()
ax.set_xlabel("excess pore pressure (kPa)")
ax.set_ylabel("depth / H (drained top at 0)")
ax.legend(fontsize=8)
ax.set_title("dots: DEM-coupled layer means; lines: Terzaghi", fontsize=9)
fig.tight_layout()
fig.savefig(f"{out}/terzaghi_profiles.png", dpi=150)
print(f"wrote {out}/terzaghi_U.png and {out}/terzaghi_profiles.png")
