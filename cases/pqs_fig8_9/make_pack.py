#!/usr/bin/env python3
"""Figure 8 pack: unit disks on a regular triangular grid with surface gap
2/11 (stationary critical curvature 2/g = 11), rows of cols disks, one disk
of the first column (marked M in the seed) offset by dx_m to the right.
Same lattice formula as PnPackTriangular in porenet/pack.c."""
import math, sys
rows, cols, gap, r, dxm = 9, 8, 2.0 / 11.0, 1.0, 0.05
s = 2 * r + gap
dy = s * math.sqrt(3) / 2
m_row = rows // 2
with open(sys.argv[1] if len(sys.argv) > 1 else "fig8.pack", "w") as f:
    f.write("# Figure 8 pack: %d x %d unit disks, triangular, gap 2/11, disk (row %d, col 0) offset by %g in x\n" % (rows, cols, m_row, dxm))
    for j in range(rows):
        for i in range(cols):
            x = r + i * s + (s / 2 if j % 2 else 0)
            y = r + j * dy
            if i == 0 and j == m_row:
                x += dxm
            f.write("%.17g %.17g %.17g\n" % (x, y, r))
