#!/usr/bin/env python3
"""Figure 10 pack: a plane cross-section of a dense random packing of equal
spheres (radius 1), with three disks removed at the entrance.

Packing method (documented, deterministic with the seed): N spheres of
radius 1 in a periodic box L x L x H are placed uniformly at random and
relaxed by projected descent on the total squared overlap (every sweep
moves both spheres of each overlapping pair apart by half their overlap,
under periodic images), the 3D form of porenet's PnPackRandom, until no
pair overlaps by more than 1e-3 radii. At the chosen volume fraction
(0.60, below random close packing ~0.64) this converges. The section
z = H/2 cuts sphere i in a disk of radius sqrt(1 - dz^2); caps smaller
than RMIN radii are dropped (they would be a few grid cells). The three
disks nearest the middle of the inlet side (x = 0) are removed, as in the
seed. Usage: make_pack.py OUT [seed]."""
import math
import sys

import numpy as np

L, H, PHI, RMIN = 20.0, 6.0, 0.60, 0.3
seed = int(sys.argv[2]) if len(sys.argv) > 2 else 7
rng = np.random.default_rng(seed)
n = int(round(PHI * L * L * H / (4.0 / 3.0 * math.pi)))
box = np.array([L, L, H])
x = rng.random((n, 3)) * box
for sweep in range(20000):
    d = x[:, None, :] - x[None, :, :]
    d -= box * np.round(d / box)  # nearest periodic image
    r = np.sqrt((d * d).sum(-1))
    np.fill_diagonal(r, np.inf)
    ov = np.clip(2.0 - r, 0, None)
    worst = ov.max()
    if worst < 1e-3:
        break
    push = (0.5 * ov / np.where(r > 0, r, 1))[:, :, None] * d
    x = (x + push.sum(1)) % box
else:
    sys.exit("packing did not relax")
z0 = H / 2
disks = []
for p in x:
    dz = abs(p[2] - z0)
    dz = min(dz, H - dz)
    if dz < 1:
        rr = math.sqrt(1 - dz * dz)
        if rr >= RMIN:
            disks.append((p[0], p[1], rr))
# remove the three disks nearest the middle of the inlet side
disks.sort(key=lambda d: math.hypot(d[0] - 0, d[1] - L / 2))
removed, disks = disks[:3], disks[3:]
with open(sys.argv[1], "w") as f:
    f.write("# cross-section z = %g of %d spheres (radius 1, periodic box %g x %g x %g, fraction %.2f, seed %d,\n" % (z0, n, L, L, H, PHI, seed))
    f.write("# overlap relaxation to < 1e-3 in %d sweeps); caps < %g dropped; removed at the inlet: %s\n" % (sweep, RMIN, " ".join("(%.3f,%.3f)" % (d[0], d[1]) for d in removed)))
    f.write("box 0 %.17g 0 %.17g\n" % (L, L))
    for d in disks:
        f.write("%.10f %.10f %.10f\n" % d)
