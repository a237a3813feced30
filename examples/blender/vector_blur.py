"""Recipe: Blender's Vector Blur node on a softvdb render's `motion` pass.

    softvdb render SCENE --frame F --passes motion -o in.exr
    blender -b --factory-startup --python examples/blender/vector_blur.py -- in.exr WIDTH HEIGHT out.exr

The EXR's layers appear on an Image node as Combined, Alpha, Depth (Z), N and
motion; motion has four channels in the order of Blender's own Vector pass,
so it goes straight into Vector Blur's Speed socket. A multilayer image
reports its size as (0, 0) in Blender until the compositor has read it, so
the render size is given here rather than taken from the image.
The result is the composite, written as an RGBA float EXR."""
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
source, width, height, target = args[0], int(args[1]), int(args[2]), args[3]

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
# The compositor runs as part of a render, which needs an engine and a camera;
# the empty render layer is not used.
scene.render.engine = "CYCLES"
scene.cycles.samples = 1
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.render.film_transparent = True
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera

scene.use_nodes = True
tree = scene.node_tree
tree.nodes.clear()
image = tree.nodes.new("CompositorNodeImage")
image.image = bpy.data.images.load(source)
blur = tree.nodes.new("CompositorNodeVecBlur")
blur.samples = 32
blur.factor = 1.0  # the shutter as a fraction of a frame
composite = tree.nodes.new("CompositorNodeComposite")
tree.links.new(image.outputs["Combined"], blur.inputs["Image"])
tree.links.new(image.outputs["Depth"], blur.inputs["Z"])
tree.links.new(image.outputs["motion"], blur.inputs["Speed"])
tree.links.new(blur.outputs["Image"], composite.inputs["Image"])

scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_mode = "RGBA"
scene.render.image_settings.color_depth = "32"
scene.render.filepath = target
bpy.ops.render.render(write_still=True)
