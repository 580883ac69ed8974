"""Figures 1 and 2 of the seed from dempore's uniaxial-flow CSV files."""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out = sys.argv[1]
with open(f"{out}/uniaxial_series.csv") as f:
    header = f.readline().lstrip("# ").strip()
p_in = float(re.search(r"p_in ([0-9.eE+-]+)", header).group(1))
s = np.genfromtxt(f"{out}/uniaxial_series.csv", delimiter=",", names=True, skip_header=1)
p = np.genfromtxt(f"{out}/uniaxial_profile.csv", delimiter=",", names=True)

fig, ax = plt.subplots(figsize=(6.4, 4.2))
ax.plot(s["T"], s["q_in"] * 1e9, "o", ms=3, color="C0", label="inflow, DEM-coupled")
ax.plot(s["T"], s["q_out"] * 1e9, "o", ms=3, color="C1", label="outflow, DEM-coupled")
ax.plot(s["T"], s["q_in_theory"] * 1e9, "-", color="C0", label="inflow, 1D diffusion")
ax.plot(s["T"], s["q_out_theory"] * 1e9, "-", color="C1", label="outflow, 1D diffusion")
ax.set_xlabel("T = c t / H$^2$")
ax.set_ylabel("flow rate (mm$^3$/s)")
ax.set_ylim(bottom=min(0, np.nanmin(s["q_out"]) * 1e9))
ax.legend(fontsize=8)
ax.set_title("Uniaxial flow: rates (Figure 1)", fontsize=10)
fig.text(0.01, 0.005, header, fontsize=5)
fig.tight_layout()
fig.savefig(f"{out}/figure1_rates.png", dpi=150)

fig, ax = plt.subplots(figsize=(5.2, 4.6))
times = np.unique(p["T"])
for i, T in enumerate(times[np.searchsorted(times, [0.05, 0.1, 0.2, 0.4, 1.0]).clip(0, len(times) - 1)]):
    sel = p["T"] == T
    ax.plot(p["p"][sel] / 1e3, p["z"][sel], "o", color=f"C{i}")
    zz = np.linspace(0, 1, 101)
    n = np.arange(1, 400)[:, None]
    th = p_in * (1 - zz - np.sum(2 / (n * np.pi) * np.sin(n * np.pi * zz) * np.exp(-n**2 * np.pi**2 * T), axis=0))
    ax.plot(th / 1e3, zz, "-", color=f"C{i}", label=f"T = {T:.2f}")
ax.set_xlabel("pore pressure (kPa)")
ax.set_ylabel("z / H (inlet at 0)")
ax.legend(fontsize=8)
ax.set_title("Uniaxial flow: pressure profiles (Figure 2)\ndots: DEM-coupled layer means; lines: 1D diffusion", fontsize=9)
fig.tight_layout()
fig.savefig(f"{out}/figure2_profiles.png", dpi=150)
print(f"wrote {out}/figure1_rates.png and {out}/figure2_profiles.png")
