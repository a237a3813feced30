#!/usr/bin/env python3
"""A block of water as SPH particles, made with numpy, meshed with softvdb:
the surface splashsurf would reconstruct, as numpy arrays and a PLY file.

    PYTHONPATH=build/python python3 examples/python/particles_to_mesh.py [OUT.ply]
"""
import sys

import numpy as np

import softvdb

# 30 × 20 × 30 particles 0.05 apart, jittered a little: r = 0.025.
rng = np.random.default_rng(0)
grid = np.stack(np.meshgrid(np.arange(30), np.arange(20), np.arange(30), indexing="ij"), axis=-1).reshape(-1, 3)
positions = grid * 0.05 + rng.normal(0.0, 0.004, grid.shape)

scene = softvdb.particles(positions, radius=0.025)          # magic 0.6, voxel size r/2
mesh = softvdb.mesh(scene, progress=lambda stage, f: None)
print(f"{len(positions)} particles: {len(mesh.vertices)} vertices, {len(mesh.quads) + len(mesh.triangles)} faces, "
      f"volume {mesh.volume:.4f} (the block holds {np.prod(np.ptp(positions, axis=0)):.4f}), "
      f"{'closed' if mesh.closed else 'open'}")
top = mesh.vertices[mesh.vertices[:, 1] > 0.9]
print(f"top surface at y = {top[:, 1].mean():.4f} ± {top[:, 1].std():.4f}")
mesh.write(sys.argv[1] if len(sys.argv) > 1 else "water.ply")
