#!/usr/bin/env python3
"""C-Sw curves of several pqs runs on one plot (Figures 9 and 11).
Usage: plot.py OUT.png DIR [DIR ...]  (each DIR holds a pqs.csv)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(5, 4))
for d, style in zip(sys.argv[2:], ("k-o", "r-s", "b-^")):
    path = os.path.join(d, "pqs.csv")
    if not os.path.exists(path):
        continue
    rows = list(csv.DictReader(open(path)))
    ax.plot([float(r["sw"]) for r in rows], [float(r["curvature"]) for r in rows], style, ms=3, label=os.path.basename(d))
ax.set_xlabel("wetting saturation Sw (-)")
ax.set_ylabel("curvature C (1 / grain radius)")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=150)
