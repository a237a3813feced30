"""Renders a softvdb VDB as a volume in Blender (Cycles, CPU): a Principled
Volume whose density is the grid named DENSITY_GRID and whose colour is `Cd`,
seen from pair_positive.yaml's camera. For looking at `density` (and at what
the `surface` level set gives when misused as a density).

    blender -b --python bench/blender_volume.py -- IN.vdb OUT.png DENSITY_GRID
"""
import bpy, sys, mathutils
argv = sys.argv[sys.argv.index("--") + 1:]
path, out, attr = argv
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.object.volume_import(filepath=path)
ob = bpy.context.selected_objects[0]
ob.rotation_euler = (1.5708, 0, 0)  # softvdb is y-up, Blender z-up
mat = bpy.data.materials.new("vol"); mat.use_nodes = True
nt = mat.node_tree
for n in list(nt.nodes): nt.nodes.remove(n)
outn = nt.nodes.new("ShaderNodeOutputMaterial")
pv = nt.nodes.new("ShaderNodeVolumePrincipled")
pv.inputs["Density"].default_value = 50.0
pv.inputs["Density Attribute"].default_value = attr
pv.inputs["Color Attribute"].default_value = "Cd"
nt.links.new(pv.outputs[0], outn.inputs["Volume"])
ob.data.materials.append(mat)
sc = bpy.context.scene
sc.render.engine = 'CYCLES'; sc.cycles.samples = 64; sc.cycles.device = 'CPU'; sc.cycles.use_denoising = False
sc.render.resolution_x, sc.render.resolution_y = 480, 270
world = bpy.data.worlds.new("w"); sc.world = world; world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.3
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", 'SUN')); sc.collection.objects.link(sun)
sun.data.energy = 3.0
sun.rotation_euler = mathutils.Vector((-0.5, 0.3, -1.0)).to_track_quat('-Z', 'Y').to_euler()
cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam")); sc.collection.objects.link(cam); sc.camera = cam
cam.location = (38, -46, 24)
cam.rotation_euler = (mathutils.Vector((6, 0, 0)) - cam.location).to_track_quat('-Z', 'Y').to_euler()
cam.data.sensor_fit = 'VERTICAL'; cam.data.angle = 0.5236
sc.render.filepath = out
bpy.ops.render.render(write_still=True)
