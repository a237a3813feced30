"""Recipe: a softvdb PLY in Blender with its velocities, for Cycles' motion blur.

Blender's PLY importer drops the `vx vy vz` properties softvdb writes. This
reads them from the file itself into a point `velocity` attribute, which
Cycles takes for motion blur in world units per second (softvdb's default
`--velocity-unit second`).

    softvdb mesh SCENE --frame F --up z -o fluid.ply
    blender -b --factory-startup --python examples/blender/ply_velocities.py -- \
        fluid.ply out.exr [SHIFT_X SHIFT_Y SHIFT_Z]

Renders with a whole-frame shutter, or, with a shift, still at that offset
(the reference the blur is checked against). The camera looks down
Blender's -y at the origin; the render is an RGBA EXR."""
import struct
import sys

import bpy

SIZES = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i", "uint": "I",
         "float": "f", "double": "d", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
         "int32": "i", "uint32": "I", "float32": "f", "float64": "d"}


def read_vertex_velocities(path):
    """The (vx, vy, vz) of each vertex of a binary little-endian PLY, or None
    where the file has none."""
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(f"{path}: not a PLY file")
        element, count, properties = None, 0, []
        while True:
            words = f.readline().split()
            if not words:
                raise ValueError(f"{path}: the header does not end")
            if words[0] == b"format" and words[1] != b"binary_little_endian":
                raise ValueError(f"{path}: only binary little-endian PLY is read here")
            if words[0] == b"element":
                element = words[1]
                if element == b"vertex":
                    count = int(words[2])
            elif words[0] == b"property" and element == b"vertex":
                properties.append((words[-1].decode(), SIZES[words[1].decode()]))
            elif words[0] == b"end_header":
                break
        names = [n for n, _ in properties]
        if not all(v in names for v in ("vx", "vy", "vz")):
            return None
        layout = struct.Struct("<" + "".join(code for _, code in properties))
        columns = [names.index(v) for v in ("vx", "vy", "vz")]
        data = f.read(layout.size * count)
        return [tuple(row[c] for c in columns) for row in layout.iter_unpack(data)]


args = sys.argv[sys.argv.index("--") + 1:]
source, target = args[0], args[1]
shift = [float(a) for a in args[2:5]] if len(args) > 4 else None

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 24  # softvdb's default frames.rate
bpy.ops.import_mesh.ply(filepath=source)
obj = bpy.context.selected_objects[0]
velocities = read_vertex_velocities(source)
if velocities is None or len(velocities) != len(obj.data.vertices):
    raise SystemExit(f"{source}: no velocities to read, or not one per vertex Blender imported")
attribute = obj.data.attributes.new("velocity", "FLOAT_VECTOR", "POINT")
attribute.data.foreach_set("vector", [c for v in velocities for c in v])

world = bpy.data.worlds.new("world")  # a white sky lights the surface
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
    obj.location = shift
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
