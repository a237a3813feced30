#!/usr/bin/env python3
"""Writes one frame of an animated softvdb scene as a still scene (for the
benchmarks that take still scenes, e.g. Blender's metaball comparison).

    bench/larva_frame.py CRAWL.yaml FRAME OUT.yaml

Needs python3-yaml.
"""
import sys

import yaml

crawl, frame, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with open(crawl) as f:
    scene = yaml.safe_load(f)
frames = {entry["frame"]: entry["keys"] for entry in scene.pop("frames")["list"]}
scene.pop("contact_magic", None)
scene["keys"] = frames[frame]
scene["description"] = f"frame {frame} of {crawl}"
with open(out, "w") as f:
    yaml.safe_dump(scene, f, default_flow_style=None, sort_keys=False)
