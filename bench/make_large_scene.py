#!/usr/bin/env python3
"""Writes scenes/large.yaml: 144 keys for benchmarks.

A coiled soft tube (a helix of overlapping ellipsoids that grow and shrink)
with superellipsoid and cylinder knobs and a few negative keys carving
dimples. Deterministic: the same file on every run.
"""
import math
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "scenes/large.yaml"
lines = [
    "description: >",
    "  Benchmark scene: 144 keys (a coiled soft tube of ellipsoids, with",
    "  superellipsoid and cylinder knobs and negative dimples), about 100 units across.",
    "magic: 0.5",
    "voxel_size: 0.25",
    "keys:",
]

def key(**fields):
    parts = []
    for name, value in fields.items():
        if isinstance(value, (list, tuple)):
            value = "[" + ", ".join(f"{v:.4g}" for v in value) + "]"
        elif isinstance(value, float):
            value = f"{value:.4g}"
        parts.append(f"{name}: {value}")
    lines.append("  - {" + ", ".join(parts) + "}")

count = 0
turns, tube = 3.0, 112
for i in range(tube):
    t = i / (tube - 1)
    angle = 2 * math.pi * turns * t
    radius = 34 - 10 * t
    center = [radius * math.cos(angle), 4 + 60 * t, radius * math.sin(angle)]
    thickness = 5 + 2.5 * math.sin(math.pi * t * 6) ** 2
    # The long axis c follows the helix tangent.
    tangent = [-radius * math.sin(angle) * 2 * math.pi * turns, 60, radius * math.cos(angle) * 2 * math.pi * turns]
    yaw = math.degrees(math.atan2(tangent[0], tangent[2]))
    pitch = -math.degrees(math.atan2(tangent[1], math.hypot(tangent[0], tangent[2])))
    hue = t
    color = [0.85 - 0.4 * hue, 0.45 + 0.3 * math.sin(math.pi * hue), 0.35 + 0.5 * hue]
    key(shape="superellipsoid", center=center, axes=[thickness, thickness, thickness * 1.6], n=2,
        rotate=[pitch, yaw, 0], color=color)
    count += 1

for j in range(24):
    i = 3 + j * 4.5
    t = i / (tube - 1)
    angle = 2 * math.pi * turns * t
    radius = 34 - 10 * t + 6.5
    center = [radius * math.cos(angle), 4 + 60 * t, radius * math.sin(angle)]
    if j % 3 == 2:
        key(shape="sphere", center=center, radius=4.0, sign=-1, color=[0.2, 0.2, 0.25])
    elif j % 2 == 0:
        key(shape="superellipsoid", center=center, axes=[3.5, 3.5, 3.5], n=4, kernel="wyvill",
            rotate=[0, math.degrees(-angle), 0], color=[0.95, 0.8, 0.3])
    else:
        key(shape="cylinder", center=center, axes=[2.5, 2.5, 5], n=2, rotate=[0, math.degrees(-angle) + 90, 0],
            color=[0.3, 0.8, 0.6])
    count += 1

for k in range(8):
    angle = 2 * math.pi * k / 8
    key(shape="algebraic", center=[12 * math.cos(angle), 2, 12 * math.sin(angle)], axes=[6, 4, 6],
        exponents=[2, 2, 2], color=[0.6, 0.6, 0.7])
    count += 1

lines += [
    "camera:",
    "  position: [110, 95, 150]",
    "  look_at: [0, 30, 0]",
    "  fov: 35",
    "  resolution: [1280, 720]",
    "lights:",
    "  - direction: [-0.5, -1, -0.3]",
    "    intensity: 0.8",
    "  - position: [60, 120, 80]",
    "    intensity: 5000  # point lights fall off as 1/d²",
    "render:",
    "  samples: 1",
    "  shadows: true",
    "ground: {height: 0}",
]
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
print(f"wrote {out}: {count} keys")
