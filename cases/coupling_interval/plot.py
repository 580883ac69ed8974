"""Inflow and outflow of the uniaxial flow test against 1D diffusion for the
coupling-interval runs: the explicit hand-over at 1, 10 and 100 DEM steps
and the undrained split at 10, 100 and 1000 (where the explicit hand-over
is unstable). Usage: plot.py OUT RUN... (RUN: a folder under OUT, e.g.
interval_1000_split)."""
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out, runs = sys.argv[1], sys.argv[2:]
fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharex=True)
theory = None
for i, run in enumerate(runs):
    try:  # a run that failed (the explicit hand-over at 1000 steps) has no series
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = np.atleast_1d(np.genfromtxt(f"{out}/{run}/uniaxial_series.csv", delimiter=",", names=True, skip_header=1))
    except (OSError, IndexError, ValueError):
        continue
    if s.size < 2:
        continue
    q_ref = s["q_in_theory"][-1]  # the steady rate the run approaches
    n = run.replace("interval_", "").replace("_split", "")
    label = f"{n} step{'s' if n != '1' else ''}" + (", split" if "split" in run else "")
    marker = "s" if "split" in run else "o"
    for ax, key in zip(axes, ("q_in", "q_out")):
        ax.plot(s["T"], s[key] / q_ref, marker, ms=3, mfc="none" if "split" in run else None, color=f"C{i}", label=label)
    if theory is None:
        theory = (s["T"], s["q_in_theory"] / q_ref, s["q_out_theory"] / q_ref)
if theory is not None:
    for ax, curve, name in zip(axes, theory[1:], ("inflow", "outflow")):
        ax.plot(theory[0], curve, "-", color="k", lw=1, label="1D diffusion")
        ax.set_title(f"{name} / steady rate", fontsize=10)
        ax.set_xlabel("T = c t / H$^2$")
        ax.set_xscale("log")
axes[0].set_ylim(0, 4)
axes[1].legend(fontsize=7, title="coupling interval", title_fontsize=7)
fig.suptitle("uniaxial flow, stiff brine (K_f = 2.2 GPa): explicit hand-over (filled) and undrained split (open)", fontsize=10)
fig.tight_layout()
fig.savefig(f"{out}/coupling_interval.png", dpi=150)
print(f"wrote {out}/coupling_interval.png")
