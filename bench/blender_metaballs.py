"""Times Blender's own metaball tessellation of a softvdb scene (benchmark only).

Run headless:

    blender -b --factory-startup --python bench/blender_metaballs.py -- SCENE.yaml VOXEL_SIZE [REPEATS]

Builds ONE metaball object with one element per key of the scene (BALL for a
sphere, ELLIPSOID for every other shape; rotate/frame, sign honoured), sets the
polygonisation cell size (`resolution` and `render_resolution`) to VOXEL_SIZE and
the threshold to 0.5, and times only the tessellation: the depsgraph
re-evaluation of the tagged metaball plus `to_mesh()`. Best of REPEATS runs
(default 3; stops after the first if that took more than 60 s).

Prints one machine-readable line:

    BLENDER_METABALL seconds=... vertices=... faces=... elements=... bbox_min=x,y,z bbox_max=x,y,z ...

Blender's field is s·(1 - r²/R²)³ (s = stiffness, R = influence radius, an
ellipsoid stretches r by size_x/y/z), not ours: the shapes differ and only the
timings compare. Each element keeps the default stiffness s = 2 and gets the
influence radius at which its lone surface (field = threshold) has the same
size as the lone key's Magic surface in softvdb, so the two meshes have a
similar extent (compare the printed bbox with the softvdb mesh's).
"""
import math
import re
import sys
import time

import bpy
import mathutils

THRESHOLD = 0.5
STIFFNESS = 2.0
SLOW_SECONDS = 60.0


# ---------------------------------------------------------------- scene file

def _scalar(text):
    text = text.strip()
    if text.startswith("[") and text.endswith("]"):
        return [_scalar(t) for t in text[1:-1].split(",") if t.strip()]
    try:
        return float(text)
    except ValueError:
        return text.strip("'\"")


def _split_top(text):
    """Splits 'a: 1, b: [1, 2], c: x' at the commas outside brackets."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p for p in parts if p.strip()]


def _tiny_yaml(path):
    """Just enough YAML for softvdb scenes written one key per line in flow style."""
    scene, keys, in_keys = {}, [], False
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].rstrip()
            if not line.strip():
                continue
            top = re.match(r"^([A-Za-z_]+):\s*(.*)$", line)
            if top:
                in_keys = top.group(1) == "keys"
                if top.group(2) and top.group(2) not in (">", "|"):
                    scene[top.group(1)] = _scalar(top.group(2))
                continue
            item = re.match(r"^\s*-\s*\{(.*)\}\s*$", line)
            if in_keys and item:
                key = {}
                for part in _split_top(item.group(1)):
                    name, _, value = part.partition(":")
                    value = value.strip()
                    if value.startswith("{"):  # frame: {a: [..], b: [..]}
                        key[name.strip()] = {
                            n.strip(): _scalar(v) for n, _, v in
                            (p.partition(":") for p in _split_top(value.strip("{}")))}
                    else:
                        key[name.strip()] = _scalar(value)
                keys.append(key)
            elif in_keys and line.lstrip().startswith("-"):
                raise SystemExit(f"{path}: only flow-style keys ('- {{...}}') are supported without PyYAML")
    scene["keys"] = keys
    return scene


def read_scene(path):
    try:
        import yaml  # Blender on Debian runs the system Python, which may have PyYAML
    except ImportError:
        return _tiny_yaml(path)
    with open(path) as f:
        return yaml.safe_load(f)


# ---------------------------------------------------------------- sizes

def _kernel(name, blobbiness):
    if name == "quartic":
        return lambda q: (1.0 - q) ** 2
    if name == "wyvill":
        return lambda q: 1.0 + q * (-22.0 / 9.0 + q * (17.0 / 9.0 - q * (4.0 / 9.0)))
    if name == "hermite":
        return lambda q: 1.0 + q * (2.0 * math.sqrt(q) - 3.0)
    if name == "blinn":
        e = math.exp(-blobbiness)
        return lambda q: (math.exp(-blobbiness * q) - e) / (1.0 - e)
    raise SystemExit(f"unknown kernel {name!r}")


def _solve_decreasing(f, level):
    """q in [0, 1] with f(q) = level for f decreasing from f(0) to f(1) = 0."""
    lo, hi = 0.0, 1.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if f(mid) > level:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def lone_surface_gauge(key, magic):
    """g (fraction of the key's half-extents) where a lone softvdb key meets Magic."""
    level = magic / float(key.get("weight", 1.0))
    if level >= 1.0:
        return 0.0
    if key["shape"] == "algebraic":
        # f = 1 - Σ|X_i/a_i|^n_i; along an axis |X/a|^n = 1 - level.
        n = min(key.get("exponents", [2.0, 2.0, 2.0]))
        return (1.0 - level) ** (1.0 / n)
    default = "wyvill" if key["shape"] == "sphere" else "quartic"
    kernel = _kernel(key.get("kernel", default), float(key.get("blobbiness", 3.0)))
    return math.sqrt(_solve_decreasing(kernel, level))


def blender_lone_gauge(stiffness, threshold):
    """r/R where s·(1 - r²/R²)³ = threshold."""
    return math.sqrt(1.0 - (threshold / stiffness) ** (1.0 / 3.0))


def rotation(key):
    if "rotate" in key:
        ra, rb, rc = (math.radians(float(v)) for v in key["rotate"])
        # Rz·Ry·Rx: about world x, then y, then z, like softvdb (docs/model.md §4).
        return mathutils.Euler((ra, rb, rc), "XYZ").to_quaternion()
    if "frame" in key:
        a = mathutils.Vector(key["frame"]["a"]).normalized()
        b = mathutils.Vector(key["frame"]["b"])
        b = (b - a * a.dot(b)).normalized()
        m = mathutils.Matrix((a, b, a.cross(b))).transposed()  # columns u_a, u_b, u_c
        return m.to_quaternion()
    return mathutils.Quaternion()


# ---------------------------------------------------------------- main

def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) not in (2, 3):
        raise SystemExit("usage: blender -b --factory-startup --python blender_metaballs.py -- SCENE.yaml VOXEL_SIZE [REPEATS]")
    scene_path, voxel_size = argv[0], float(argv[1])
    repeats = int(argv[2]) if len(argv) == 3 else 3

    scene = read_scene(scene_path)
    magic = float(scene.get("magic", 0.5))
    keys = scene["keys"]

    # Empty scene: --factory-startup still brings the cube, camera and light.
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob, do_unlink=True)

    mb = bpy.data.metaballs.new("SoftvdbBench")
    mb.threshold = THRESHOLD
    mb.update_method = "UPDATE_ALWAYS"
    mb.resolution = mb.render_resolution = 8.0  # coarse while building
    scale = 1.0 / blender_lone_gauge(STIFFNESS, THRESHOLD)
    negatives = 0
    for key in keys:
        el = mb.elements.new()
        el.co = [float(v) for v in key["center"]]
        el.stiffness = STIFFNESS
        g = lone_surface_gauge(key, magic)
        if key["shape"] == "sphere":
            el.type = "BALL"
            el.radius = scale * g * float(key["radius"])
        else:
            axes = [float(v) for v in key["axes"]]
            big = max(axes)
            el.type = "ELLIPSOID"
            el.radius = scale * g * big
            el.size_x, el.size_y, el.size_z = (a / big for a in axes)  # size_* ≤ 20 in RNA
            el.rotation = rotation(key)
        if float(key.get("sign", 1.0)) < 0.0:
            el.use_negative = True
            negatives += 1

    obj = bpy.data.objects.new("SoftvdbBench", mb)
    bpy.context.scene.collection.objects.link(obj)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    depsgraph.update()  # coarse evaluation, untimed

    best = None
    for run in range(repeats):
        # Setting the cell size tags the metaball; tag it explicitly as well so
        # every run re-tessellates instead of reusing the evaluated mesh.
        mb.resolution = voxel_size
        mb.render_resolution = voxel_size
        mb.update_tag()
        t0 = time.perf_counter()
        depsgraph.update()
        t1 = time.perf_counter()
        ob_eval = obj.evaluated_get(depsgraph)
        mesh = ob_eval.to_mesh()
        t2 = time.perf_counter()
        nv, nf = len(mesh.vertices), len(mesh.polygons)
        coords = [0.0] * (3 * nv)
        mesh.vertices.foreach_get("co", coords)
        ob_eval.to_mesh_clear()
        seconds = t2 - t0
        print(f"BLENDER_RUN run={run + 1} seconds={seconds:.4f} depsgraph={t1 - t0:.4f} "
              f"to_mesh={t2 - t1:.4f} vertices={nv} faces={nf}", flush=True)
        if best is None or seconds < best[0]:
            best = (seconds, nv, nf, coords)
        if seconds > SLOW_SECONDS:
            break
        # Make the next run start from a different state, so it must redo the work.
        mb.resolution = mb.render_resolution = 8.0
        depsgraph.update()

    seconds, nv, nf, coords = best
    if nv == 0:
        raise SystemExit("Blender produced an empty mesh")
    lo = [min(coords[i::3]) for i in range(3)]
    hi = [max(coords[i::3]) for i in range(3)]
    fmt = lambda v: ",".join(f"{x:.4g}" for x in v)
    print(f"BLENDER_METABALL seconds={seconds:.4f} vertices={nv} faces={nf} elements={len(keys)} "
          f"negative={negatives} resolution={voxel_size:g} threshold={THRESHOLD:g} "
          f"bbox_min={fmt(lo)} bbox_max={fmt(hi)} blender={bpy.app.version_string}", flush=True)


main()
