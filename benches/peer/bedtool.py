#!/usr/bin/env python3
"""Beds of the peer benchmark (docs/peer-benchmark.md).

  bedtool.py tile BASE.xyr K > bed.xyr    the base cell (width 0.21 m) tiled K times along x
  bedtool.py lammps BED.xyr K > bed.data  a bed as a LAMMPS data file (atom_style sphere)

A bed is `x y r` per line (metres), `#` lines are comments. Tiling copies
the cell at x + t*0.21 (t = 0..K-1) in double precision, so every tile is
the same bed and contacts per disc do not depend on K.
"""
import sys

W0 = 0.21        # width of the base cell (m)
YTOP = 0.25      # top wall (m)
RHO = 2650.0     # density (kg/m^3)


def read_xyr(path):
    discs = []
    with open(path) as f:
        for line in f:
            s = line.split("#", 1)[0].split()
            if s:
                discs.append(tuple(float(v) for v in s[:3]))
    return discs


def tile(discs, k):
    return [(x + t * W0, y, r) for t in range(k) for (x, y, r) in discs]


def main(argv):
    if len(argv) != 3 or argv[0] not in ("tile", "lammps") or not argv[2].isdigit() or int(argv[2]) < 1:
        sys.stderr.write(__doc__)
        return 2
    cmd, path, k = argv[0], argv[1], int(argv[2])
    base = read_xyr(path)
    discs = tile(base, k) if cmd == "tile" else read_xyr(path)
    out = sys.stdout
    w = W0 * k
    if cmd == "tile":
        out.write("# 2D disc bed (units: m). x periodic in [0, %.17g); walls at y = 0 and y = %.17g\n" % (w, YTOP))
        out.write("# N %d (%s tiled %d x along x)\n# columns: x y r\n" % (len(discs), path.rsplit("/", 1)[-1], k))
        for x, y, r in discs:
            out.write("%.17g %.17g %.17g\n" % (x, y, r))
    else:
        out.write("peer bed2d, %d discs\n\n%d atoms\n1 atom types\n\n" % (len(discs), len(discs)))
        out.write("0.0 %.17g xlo xhi\n0.0 %.17g ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n" % (w, YTOP))
        for i, (x, y, r) in enumerate(discs):
            out.write("%d 1 %.17g %.17g %.17g %.17g 0.0\n" % (i + 1, 2.0 * r, RHO, x, y))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
