"""Recipe: a key's matte out of a softvdb render's Cryptomatte layers, picked by
its id in Blender's Cryptomatte node (the V2 node, image source).

    softvdb render SCENE --passes cryptomatte -o in.exr
    blender -b --factory-startup --python examples/blender/cryptomatte.py -- in.exr KEY_ID

The render size is set to the EXR's here (128x72): a multilayer image reports
its size as (0, 0) in Blender. Writes the matte to in.exr.KEY_ID.exr and
prints its mean."""
import bpy, sys
path, name = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 128, 72, 100
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera
scene.render.engine = 'BLENDER_WORKBENCH'
scene.use_nodes = True
tree = scene.node_tree
for node in list(tree.nodes):
    tree.nodes.remove(node)
image = bpy.data.images.load(path)
crypto = tree.nodes.new("CompositorNodeCryptomatteV2")
crypto.source = 'IMAGE'
crypto.image = image
crypto.layer_name = "CryptoKey"
crypto.matte_id = name
composite = tree.nodes.new("CompositorNodeComposite")
tree.links.new(crypto.outputs["Matte"], composite.inputs["Image"])
scene.render.image_settings.file_format = 'OPEN_EXR'
scene.render.filepath = path + "." + name + ".exr"
bpy.ops.render.render(write_still=True)
values = bpy.data.images.load(scene.render.filepath).pixels[:][0::4]
print("MATTE", name, f"{sum(values) / len(values):.5f}")
