#!/usr/bin/env python3
"""The settled bed of a LIGGGHTS custom dump (columns id x y z radius, z up), to set beside hotbed's.

usage: bed_height.py DUMP [WIDTH=0.154] [DEPTH=0.001]

Prints the particle count and diameter, the top of the highest particle, the surface height (the top of
the highest particle in each strip five diameters wide, averaged over the strips), and the solid fraction
below that surface by volume over the slab WIDTH x DEPTH and, for a bed one diameter deep, by area over the
width (the 2-D packing). The last ATOMS block of the dump is read.
"""
import math
import sys


def last_atoms(path):
    """(x, y, z, radius) of every particle in the last ATOMS block of the dump."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    cols = [names.index(c) for c in ("x", "y", "z", "radius")]
    rows = []
    for line in lines[start + 1:]:
        if line.startswith("ITEM:"):
            break
        v = line.split()
        rows.append(tuple(float(v[c]) for c in cols))
    return rows


def main():
    path = sys.argv[1]
    width = float(sys.argv[2]) if len(sys.argv) > 2 else 0.154
    depth = float(sys.argv[3]) if len(sys.argv) > 3 else 0.001
    rows = last_atoms(path)
    n = len(rows)
    r = max(p[3] for p in rows)
    d = 2.0 * r
    top = max(z + rad for _, _, z, rad in rows)
    strips = max(1, int(width / (5.0 * d)))
    strip_top = [0.0] * strips
    for x, _, z, rad in rows:
        k = min(strips - 1, max(0, int(x / width * strips)))
        strip_top[k] = max(strip_top[k], z + rad)
    surface = sum(strip_top) / strips
    volume = sum(4.0 / 3.0 * math.pi * rad ** 3 for *_, rad in rows)
    area = sum(math.pi * rad ** 2 for *_, rad in rows)
    print(f"particles {n}, diameter {d:.4g} m")
    print(f"top of the highest particle {top:.5f} m, surface {surface:.5f} m")
    line = f"solid fraction below the surface: {volume / (width * depth * surface):.4f} by volume"
    if depth < 1.5 * d:
        line += f", {area / (width * surface):.4f} by area"
    print(line)


if __name__ == "__main__":
    main()
