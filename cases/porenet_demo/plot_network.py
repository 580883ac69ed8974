#!/usr/bin/python3
"""Picture of a porenet HDF5 file: pores coloured by pressure, grains in
grey, throats drawn with width growing with their conductance.
usage: plot_network.py NETWORK.h5 OUT.png"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection, PolyCollection

h5, out = sys.argv[1], sys.argv[2]
with h5py.File(h5) as f:
    xy = f["grains/xy"][:]
    r = f["grains/radius"][:]
    cells = f["pores/cells"][:]
    p = f["pores/pressure"][:]
    node = f["pores/node"][:]
    pq = f["throats/pores"][:]
    g = f["throats/conductance"][:]
polys, k = [], 0
while k < len(cells):
    m = cells[k + 1]
    polys.append(xy[cells[k + 2:k + 2 + m]])
    k += 2 + m
scale = 1e3  # m -> mm
fig, ax = plt.subplots(figsize=(7.5, 7), dpi=150)
pc = PolyCollection([q * scale for q in polys], array=p, cmap="viridis", edgecolors="none")
ax.add_collection(pc)
ax.add_collection(EllipseCollection(2 * r * scale, 2 * r * scale, 0, units="x", offsets=xy * scale,
                                    transOffset=ax.transData, facecolors="0.75", edgecolors="0.4", linewidths=0.2))
inner = pq[:, 1] >= 0
seg = np.stack([node[pq[inner, 0]], node[pq[inner, 1]]], axis=1) * scale
width = 0.2 + 1.5 * (np.log10(g[inner]) - np.log10(g[inner]).min()) / max(np.ptp(np.log10(g[inner])), 1e-12)
ax.add_collection(LineCollection(seg, linewidths=width, colors="w", alpha=0.6))
ax.set_aspect("equal")
ax.autoscale()
ax.set_xlabel("x (mm)")
ax.set_ylabel("y (mm)")
fig.colorbar(pc, ax=ax, label="pore pressure (Pa), unit drop across y")
ax.set_title("porenet: pores by pressure, throats by log conductance")
fig.savefig(out, bbox_inches="tight")
print(f"wrote {out}")
