"""Recipe: a softvdb VDB as a Cycles volume, with motion blur from its `v` grid.

    softvdb vdb SCENE --frame F --up z --grids density,Cd,v -o fluid.vdb
    blender -b --factory-startup --python examples/blender/volume_motion_blur.py -- \
        fluid.vdb out.exr [UNIT [SHIFT_X SHIFT_Y SHIFT_Z]]

The material reads `density` (and colours it by `Cd`). Blender takes `v` as
the velocity grid by itself; its unit must match the one the VDB was written
with: UNIT is SECOND (softvdb's default, `--velocity-unit second`, with the
scene's frame rate set in Blender) or FRAME (`--velocity-unit frame`). The
shutter is a whole frame. With a shift, the volume is rendered still at that
offset instead (Blender's axes), the reference the blur is checked against.
The camera looks down Blender's -y at the origin; the render is an RGBA EXR."""
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
source, target = args[0], args[1]
unit = args[2] if len(args) > 2 else "SECOND"
shift = [float(a) for a in args[3:6]] if len(args) > 5 else None

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 24  # softvdb's default frames.rate
bpy.ops.object.volume_import(filepath=source)
volume = bpy.context.selected_objects[0]
volume.data.grids.load()
volume.data.velocity_grid = "v"
volume.data.velocity_unit = unit
volume.data.velocity_scale = 1.0

material = bpy.data.materials.new("density")
material.use_nodes = True
nodes = material.node_tree.nodes
principled = nodes.get("Principled Volume") or nodes.new("ShaderNodeVolumePrincipled")
principled.inputs["Density"].default_value = 20.0
principled.inputs["Density Attribute"].default_value = "density"
principled.inputs["Color Attribute"].default_value = "Cd"
material.node_tree.links.new(principled.outputs[0], nodes["Material Output"].inputs["Volume"])
volume.data.materials.append(material)

world = bpy.data.worlds.new("world")  # a white sky lights the volume
world.color = (1.0, 1.0, 1.0)
scene.world = world
scene.render.engine = "CYCLES"
scene.cycles.samples = 32
scene.cycles.use_denoising = False
scene.render.film_transparent = True
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 96, 48, 100
if shift is None:
    scene.render.use_motion_blur = True
    scene.cycles.motion_blur_position = "CENTER"
    scene.render.motion_blur_shutter = 1.0
else:
    volume.location = shift
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera
camera.location = (0.0, -30.0, 0.0)
camera.rotation_euler = (1.5707963267948966, 0.0, 0.0)
camera.data.type = "ORTHO"
camera.data.ortho_scale = 24.0

scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_mode = "RGBA"
scene.render.image_settings.color_depth = "32"
scene.render.filepath = target
bpy.ops.render.render(write_still=True)
