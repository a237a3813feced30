#!/usr/bin/env python3
"""Tiles a legacy VTK particle frame (POINTS n float, binary big-endian, as
SPlisHSPlasH writes it) into a larger frame: copies on a k×k×k lattice,
spaced apart by the frame's extent plus a gap, so each copy is the same
fluid. Writes POINTS and an id array, binary big-endian. Usage:

    tile_particles.py IN.vtk OUT.vtk --count N     # at least N particles
"""
import argparse
import math
import re

import numpy as np


def read_points(path):
    data = open(path, "rb").read()
    m = re.search(rb"POINTS (\d+) float\n", data)
    n = int(m.group(1))
    return np.frombuffer(data, ">f4", 3 * n, m.end()).reshape(n, 3).astype(np.float64)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--count", type=int, required=True)
    args = parser.parse_args()
    p = read_points(args.input)
    k = math.ceil((args.count / len(p)) ** (1.0 / 3.0))
    extent = p.max(0) - p.min(0) + 0.5
    shifts = np.array([[i, j, l] for i in range(k) for j in range(k) for l in range(k)], float) * extent
    shifts = shifts[: math.ceil(args.count / len(p))]
    tiled = (p[None, :, :] + shifts[:, None, :]).reshape(-1, 3).astype(">f4")
    n = len(tiled)
    with open(args.output, "wb") as f:
        f.write(b"# vtk DataFile Version 4.1\ntiled particles\nBINARY\nDATASET UNSTRUCTURED_GRID\n")
        f.write(b"POINTS %d float\n" % n + tiled.tobytes() + b"\n")
        # A vertex cell a particle, as SPlisHSPlasH writes them (splashsurf's reader wants them).
        cells = np.column_stack([np.ones(n, ">i4"), np.arange(n, dtype=">i4")])
        f.write(b"CELLS %d %d\n" % (n, 2 * n) + cells.astype(">i4").tobytes() + b"\n")
        f.write(b"CELL_TYPES %d\n" % n + np.ones(n, ">i4").tobytes() + b"\n")
        f.write(b"POINT_DATA %d\nSCALARS id unsigned_int 1\nLOOKUP_TABLE id_table\n" % n)
        f.write(np.arange(n, dtype=">u4").tobytes() + b"\n")
    print("%d particles in %d copies" % (n, len(shifts)))


if __name__ == "__main__":
    main()
