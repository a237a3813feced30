"""Recipe: a softvdb export stands upright in Blender (z-up) as imported
with the importers' defaults: a VDB or a PLY written with `--up z`, an OBJ
with the default `--up y` (Blender's OBJ importer turns y-up itself).

    blender -b --factory-startup --python examples/blender/orientation.py -- FILE...

Prints, per file, the imported object's world bounding box extents (x, y, z)."""
import sys

import bpy
import mathutils

bpy.ops.wm.read_factory_settings(use_empty=True)
for path in sys.argv[sys.argv.index("--") + 1:]:
    before = set(bpy.data.objects)
    if path.endswith(".vdb"):
        bpy.ops.object.volume_import(filepath=path, files=[{"name": path.split("/")[-1]}],
                                     directory=path.rsplit("/", 1)[0] + "/")
    elif path.endswith(".ply"):
        bpy.ops.import_mesh.ply(filepath=path)
    else:
        bpy.ops.wm.obj_import(filepath=path)  # its defaults: forward -Z, up Y
    obj = (set(bpy.data.objects) - before).pop()
    bpy.context.view_layer.update()
    corners = [obj.matrix_world @ mathutils.Vector(c) for c in obj.bound_box]
    extent = [max(c[i] for c in corners) - min(c[i] for c in corners) for i in range(3)]
    print("EXTENT", path.split("/")[-1], " ".join("%.3f" % e for e in extent))
