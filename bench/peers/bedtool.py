#!/usr/bin/python3
"""Geometry helper for the peer benchmark (BENCH.md problem); no third-party modules.

  bedtool.py lattice SIZE OUT.data        jittered simple-cubic lattice (pitch 5.5 mm, 29 layers)
  bedtool.py fromdump DUMP OUT.data SIZE  settled LAMMPS dump (id x y z) -> data file, velocities 0
  bedtool.py fromxyz XYZ SIZE OUT.data    furrow bench bed cache (x y z per line) -> data file
  bedtool.py plate SIZE BED.data OUT.stl  plate start geometry: prints LAMMPS/LIGGGHTS -var pairs
                                          and writes the plate as a closed 12-triangle ASCII STL

The same data file (LAMMPS atom_style sphere = LIGGGHTS atom_style granular: id type diameter
density x y z) feeds both peers, so they start from the identical settled bed.
"""
import random
import sys

PITCH = 0.0055
D = 0.005
R = D / 2
RHO = 2650.0
LAYERS = 29  # 29 lattice layers give N ~ 35,200 (small) / 227,600 (big) as in BENCH.md
BINS = {"small": (0.25, 0.15), "big": (0.6, 0.4)}
BOX_Z = 0.3  # bin height (open top; the z boundary is shrink-wrapped above it)
# Plate (BENCH.md): 5 mm thick along x, 0.1 m wide (y), working depth 40 mm below the bed
# surface; it reaches 60 mm above the surface (same block as bench/engine); start centre x = 0.04 m.
PLATE_HALF = (0.0025, 0.05, 0.05)
PLATE_X0 = 0.04
PLATE_DEPTH = 0.04


def write_data(path, lx, ly, pts):
    with open(path, "w") as f:
        f.write("furrow peer benchmark bed\n\n%d atoms\n1 atom types\n\n" % len(pts))
        f.write("0 %.6f xlo xhi\n0 %.6f ylo yhi\n0 %.6f zlo zhi\n\nAtoms\n\n" % (lx, ly, BOX_Z))
        for i, (x, y, z) in enumerate(pts, 1):
            f.write("%d 1 %g %g %.9f %.9f %.9f\n" % (i, D, RHO, x, y, z))


def read_data(path):
    pts, lx, ly, on = [], 0.0, 0.0, False
    with open(path) as f:
        for line in f:
            w = line.split()
            if len(w) == 4 and w[2] == "xlo":
                lx = float(w[1])
            elif len(w) == 4 and w[2] == "ylo":
                ly = float(w[1])
            elif w and w[0] == "Atoms":
                on = True
            elif on and len(w) >= 7:
                pts.append(tuple(float(v) for v in w[4:7]))
    return lx, ly, pts


def lattice(size, out):
    lx, ly = BINS[size]
    nx, ny = int((lx - PITCH) / PITCH) + 1, int((ly - PITCH) / PITCH) + 1
    # Jitter +-0.2 mm per coordinate: two neighbours close by at most 0.4 mm < the 0.5 mm gap,
    # so the lattice starts without overlaps, but it is not a stable stack and collapses.
    rng = random.Random(1)
    j = lambda: rng.uniform(-0.0002, 0.0002)
    pts = [(PITCH * (a + 0.5) + j(), PITCH * (b + 0.5) + j(), PITCH * (k + 0.5) + j())
           for k in range(LAYERS) for b in range(ny) for a in range(nx)]
    write_data(out, lx, ly, pts)
    print("lattice %s: %d x %d x %d = %d particles" % (size, nx, ny, LAYERS, len(pts)))


def fromdump(dump, out, lx, ly):
    rows, on = [], False
    with open(dump) as f:
        for line in f:
            if line.startswith("ITEM: ATOMS"):
                on = True
                continue
            if on and line.strip():
                w = line.split()
                rows.append((int(w[0]), float(w[1]), float(w[2]), float(w[3])))
    rows.sort()
    write_data(out, lx, ly, [r[1:] for r in rows])
    print("bed %s: %d particles" % (out, len(rows)))


def surface(pts):
    """Bed surface = 99th percentile of particle centre height + R (as bench/engine)."""
    z = sorted(p[2] for p in pts)
    return z[int(0.99 * len(z))] + R


def plate(size, bed, out_stl):
    lx, ly, pts = read_data(bed)
    s = surface(pts)
    hx, hy, hz = PLATE_HALF
    cx, cy, cz = PLATE_X0, ly / 2, s - PLATE_DEPTH + hz
    lo = (cx - hx, cy - hy, cz - hz)
    hi = (cx + hx, cy + hy, cz + hz)
    # 8 corners, 12 outward triangles
    c = [(lo[0] if i & 1 == 0 else hi[0], lo[1] if i & 2 == 0 else hi[1],
          lo[2] if i & 4 == 0 else hi[2]) for i in range(8)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    with open(out_stl, "w") as f:
        f.write("solid plate\n")
        for a, b, cc, d in faces:
            for tri in ((a, b, cc), (a, cc, d)):
                p0, p1, p2 = (c[t] for t in tri)
                u = [p1[k] - p0[k] for k in range(3)]
                v = [p2[k] - p0[k] for k in range(3)]
                n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
                f.write(" facet normal %g %g %g\n  outer loop\n" % n)
                for p in (p0, p1, p2):
                    f.write("   vertex %.9g %.9g %.9g\n" % p)
                f.write("  endloop\n endfacet\n")
        f.write("endsolid plate\n")
    # -var pairs for the decks: plate box and the removal box (plate grown by one radius)
    print("-var pxlo %.9g -var pxhi %.9g -var pylo %.9g -var pyhi %.9g -var pzlo %.9g -var pzhi %.9g"
          % (lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]))
    sys.stderr.write("bed surface %.4f m, plate z %.4f..%.4f m\n" % (s, lo[2], hi[2]))


def main(a):
    if a[0] == "lattice":
        lattice(a[1], a[2])
    elif a[0] == "fromdump":
        lx, ly = BINS[a[3]]
        fromdump(a[1], a[2], lx, ly)
    elif a[0] == "fromxyz":
        lx, ly = BINS[a[2]]
        with open(a[1]) as f:
            pts = [tuple(float(v) for v in l.split()[:3]) for l in f if l.strip()]
        write_data(a[3], lx, ly, pts)
        print("bed %s: %d particles (from %s)" % (a[3], len(pts), a[1]))
    elif a[0] == "plate":
        plate(a[1], a[2], a[3])
    else:
        sys.exit("bedtool.py: unknown command '%s' (lattice, fromdump, fromxyz, plate)" % a[0])


if __name__ == "__main__":
    main(sys.argv[1:])
