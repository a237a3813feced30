#!/usr/bin/env python3
"""Compares two closed triangle or quad meshes (OBJ or PLY): enclosed volume,
area, and the share of each mesh's vertices within a distance of the other
mesh's surface (the nearest point of the triangles around the other mesh's
16 nearest vertices). Usage:

    compare_meshes.py A B --within D        # prints one line of figures

Needs numpy and scipy (a KD-tree)."""
import argparse
import struct
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                vertices.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                faces.append([int(w.split("/")[0]) - 1 for w in line.split()[1:]])
    return np.array(vertices), faces


def read_ply(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    fmt = [l for l in header if l.startswith("format")][0].split()[1]
    if fmt != "binary_little_endian":
        raise SystemExit(path + ": only binary little-endian PLY")
    elements, current = [], None
    sizes = {"float": 4, "double": 8, "uchar": 1, "uint8": 1, "int": 4, "uint": 4, "float32": 4, "int32": 4, "uint32": 4}
    codes = {"float": "f", "double": "d", "uchar": "B", "uint8": "B", "int": "i", "uint": "I", "float32": "f", "int32": "i", "uint32": "I"}
    for line in header:
        w = line.split()
        if not w:
            continue
        if w[0] == "element":
            current = {"name": w[1], "count": int(w[2]), "props": []}
            elements.append(current)
        elif w[0] == "property":
            current["props"].append(w[1:])
    at = end
    vertices, faces = None, []
    for e in elements:
        if e["name"] == "vertex":
            dtype = np.dtype([(p[-1], "<" + codes[p[0]]) for p in e["props"]])
            rows = np.frombuffer(data, dtype, e["count"], at)
            at += dtype.itemsize * e["count"]
            vertices = np.column_stack([rows["x"], rows["y"], rows["z"]]).astype(np.float64)
        elif e["name"] == "face":
            count_type, item_type = e["props"][0][1], e["props"][0][2]
            for _ in range(e["count"]):
                (n,) = struct.unpack_from("<" + codes[count_type], data, at)
                at += sizes[count_type]
                faces.append(list(struct.unpack_from("<%d%s" % (n, codes[item_type]), data, at)))
                at += n * sizes[item_type]
    return vertices, faces


def read(path):
    return read_ply(path) if path.lower().endswith(".ply") else read_obj(path)


def triangles(faces):
    tris = []
    for f in faces:
        for k in range(1, len(f) - 1):
            tris.append((f[0], f[k], f[k + 1]))
    return np.array(tris)


def closest_on_triangles(p, a, b, c):
    """The closest points of triangles abc to points p (Ericson, Real-Time
    Collision Detection 5.1.5), row by row."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    out = np.empty_like(p)
    done = np.zeros(len(p), bool)

    def take(mask, value):
        m = mask & ~done
        out[m] = value[m]
        done[m] = True

    take((d1 <= 0) & (d2 <= 0), a)
    take((d3 >= 0) & (d4 <= d3), b)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = d1 / (d1 - d3)
        take((vc <= 0) & (d1 >= 0) & (d3 <= 0), a + v[:, None] * ab)
        take((d6 >= 0) & (d5 <= d6), c)
        w = d2 / (d2 - d6)
        take((vb <= 0) & (d2 >= 0) & (d6 <= 0), a + w[:, None] * ac)
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        take((va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0), b + w[:, None] * (c - b))
        denom = 1.0 / (va + vb + vc)
        v, w = vb * denom, vc * denom
        take(np.ones(len(p), bool), a + v[:, None] * ab + w[:, None] * ac)
    return out


def surface_distance(points, vertices, faces, k=16):
    """Each point's distance to the mesh (vertices, faces), over the
    triangles around its k nearest vertices."""
    t = triangles(faces)
    incident = [[] for _ in range(len(vertices))]
    for i, tri in enumerate(t):
        for v in tri:
            incident[v].append(i)
    _, near = cKDTree(vertices).query(points, k=k)
    best = np.full(len(points), np.inf)
    for column in range(k):
        for slot in range(max(len(x) for x in incident)):
            rows = np.array([incident[v][slot] if slot < len(incident[v]) else -1 for v in near[:, column]])
            ok = rows >= 0
            if not ok.any():
                continue
            q = closest_on_triangles(points[ok], vertices[t[rows[ok], 0]], vertices[t[rows[ok], 1]], vertices[t[rows[ok], 2]])
            best[ok] = np.minimum(best[ok], np.linalg.norm(points[ok] - q, axis=1))
    return best


def measures(vertices, faces):
    t = triangles(faces)
    a, b, c = vertices[t[:, 0]], vertices[t[:, 1]], vertices[t[:, 2]]
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
    return volume, area


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--within", type=float, required=True, help="distance, world units")
    args = parser.parse_args()
    va, fa = read(args.a)
    vb, fb = read(args.b)
    volume_a, area_a = measures(va, fa)
    volume_b, area_b = measures(vb, fb)
    near_ab = (surface_distance(va, vb, fb) <= args.within).mean()
    near_ba = (surface_distance(vb, va, fa) <= args.within).mean()
    print("volume %.6g / %.6g = %.4f, area %.6g / %.6g = %.4f, within %g: %.1f%% of A's vertices, %.1f%% of B's"
          % (volume_a, volume_b, volume_a / volume_b, area_a, area_b, area_a / area_b, args.within,
             100 * near_ab, 100 * near_ba))


if __name__ == "__main__":
    sys.exit(main())
