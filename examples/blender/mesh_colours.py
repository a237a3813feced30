"""Recipe: a softvdb OBJ or PLY in Blender with its vertex colours, which are
the keys' linear colours (the OBJ's as floats, the PLY's as sRGB bytes).

    blender -b --factory-startup --python examples/blender/mesh_colours.py -- MESH

The OBJ is imported y-up (Blender's importer turns it upright); a PLY needs
`--up z` to stand upright. Prints the colour attribute count and the mean
colour of the vertices near the two lone keys of the test scene, for
blender_import_test.sh."""
import bpy, mathutils, sys
path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
if path.endswith(".obj"):
    bpy.ops.wm.obj_import(filepath=path, forward_axis='NEGATIVE_Z', up_axis='Y')
else:
    bpy.ops.import_mesh.ply(filepath=path)
mesh = bpy.context.selected_objects[0].data
colours = mesh.color_attributes
print("ATTRIBUTES", len(colours))
if colours:
    c = colours[0]
    # Per vertex, whichever domain the importer chose. The two lone keys
    # lie on x, which both importers keep as it is.
    per_vertex = {}
    if c.domain == 'POINT':
        for i, v in enumerate(c.data):
            per_vertex[i] = tuple(v.color[:3])
    else:
        for loop in mesh.loops:
            per_vertex[loop.vertex_index] = tuple(c.data[loop.index].color[:3])
    for name, centre in (("red", (0, 0, 0)), ("blue", (20, 0, 0))):
        near = [per_vertex[i] for i, v in enumerate(mesh.vertices) if (v.co - mathutils.Vector(centre)).length < 5]
        mean = [sum(x[k] for x in near) / len(near) for k in range(3)]
        print("KEY", name, len(near), " ".join(f"{m:.4f}" for m in mean))
