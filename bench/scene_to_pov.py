#!/usr/bin/python3
"""Writes a POV-Ray scene of a softvdb scene's keys that POV-Ray's blob holds
exactly: n = 2 superellipsoids (and spheres) with the quartic kernel. Other keys
are left out and counted on stderr.

POV-Ray's blob component `sphere { <0,0,0>, 1, w scale <a,b,c> rotate <Ra,Rb,Rc>
translate p }` is the field w·(1 - g²)² of our key, its threshold our Magic;
its rotate turns about x, then y, then z like ours. `right -x*W/H` makes its
camera right-handed like ours; `angle` is its horizontal field of view.

Usage: bench/scene_to_pov.py SCENE.yaml OUT.pov [--shadows]
"""
import math
import sys

import yaml


def main():
    scene_path, out_path = sys.argv[1], sys.argv[2]
    shadows = "--shadows" in sys.argv[3:]
    with open(scene_path) as f:
        scene = yaml.safe_load(f)
    cam = scene["camera"]
    width, height = cam.get("resolution", [640, 360])
    vfov = cam.get("fov", 30)
    hfov = 2 * math.degrees(math.atan(math.tan(math.radians(vfov) / 2) * width / height))
    fmt = lambda v: "<" + ",".join(f"{x:.9g}" for x in v) + ">"
    lines = ["#version 3.7;", "global_settings { assumed_gamma 1.0 }",
             f"camera {{ perspective location {fmt(cam['position'])} right -x*{width / height:.9g} up y "
             f"sky {fmt(cam.get('up', [0, 1, 0]))} angle {hfov:.9g} look_at {fmt(cam['look_at'])} }}"]
    for light in scene.get("lights", [{"direction": [-0.5, -1, -0.3]}]):
        if "direction" in light:
            d = light["direction"]
            n = math.sqrt(sum(x * x for x in d))
            pos = [-1e5 * x / n for x in d]
            lines.append(f"light_source {{ {fmt(pos)} color rgb {light.get('intensity', 1):.9g} parallel "
                         f"point_at <0,0,0> {'' if shadows else 'shadowless'} }}")
        else:
            lines.append(f"light_source {{ {fmt(light['position'])} color rgb 1 {'' if shadows else 'shadowless'} }}")
    if "ground" in scene:
        lines.append(f"plane {{ y, {scene['ground'].get('height', 0):.9g} pigment {{ color rgb 0.5 }} }}")
    lines.append(f"blob {{ threshold {scene.get('magic', 0.5):.9g}")
    kept = skipped = 0
    for key in scene["keys"]:
        shape, kernel = key["shape"], key.get("kernel")
        exact = (shape == "superellipsoid" and key.get("n", 2) == 2 and kernel in (None, "quartic")) or (
            shape == "sphere" and kernel == "quartic")
        if not exact or "frame" in key:
            skipped += 1
            continue
        axes = [key["radius"]] * 3 if shape == "sphere" else key["axes"]
        strength = key.get("weight", 1) * key.get("sign", 1)
        lines.append(f"  sphere {{ <0,0,0>, 1, {strength:.9g} scale {fmt(axes)} rotate {fmt(key.get('rotate', [0, 0, 0]))}"
                     f" translate {fmt(key['center'])} pigment {{ color rgb {fmt(key.get('color', [0.8] * 3))} }} }}")
        kept += 1
    lines.append("  finish { diffuse 0.9 ambient 0.08 } }")
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"scene_to_pov: {kept} keys written, {skipped} not exact in POV-Ray left out", file=sys.stderr)


if __name__ == "__main__":
    main()
