"""Recipe: a softvdb VDB as a Cycles volume whose density is the `density`
grid.

    blender -b --factory-startup --python examples/blender/volume_density.py -- VOLUME.vdb OUT.png

Prints the grids Blender read with their types, then renders 64x64 from above
(Blender's z, softvdb's y without --up z) with a transparent film."""
import bpy, sys
path, out = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.object.volume_import(filepath=path)
volume = bpy.context.selected_objects[0]
volume.data.grids.load()
print("GRIDS", " ".join(sorted(f"{g.name}:{g.data_type}" for g in volume.data.grids)))
material = bpy.data.materials.new("density")
material.use_nodes = True
nodes = material.node_tree.nodes
principled = nodes.get("Principled Volume") or nodes.new("ShaderNodeVolumePrincipled")
principled.inputs["Density"].default_value = 50.0
principled.inputs["Density Attribute"].default_value = "density"
material.node_tree.links.new(principled.outputs[0], nodes["Material Output"].inputs["Volume"])
volume.data.materials.append(material)
scene = bpy.context.scene
scene.render.engine = 'CYCLES'
scene.cycles.samples = 16
scene.cycles.use_denoising = False
scene.render.film_transparent = True
scene.render.resolution_x, scene.render.resolution_y = 64, 64
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera
camera.location = (0, 0, 20)  # straight down Blender's z (softvdb's y) on the red key
camera.data.angle = 0.9
bpy.ops.render.render()
image = bpy.data.images["Render Result"]
image.save_render(out)
