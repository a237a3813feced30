#!/usr/bin/env bash
# softvdb's exports opened in Blender (3.4, headless), as a user takes them
# into a DCC: the OBJ and PLY import with their vertex colours, read back as
# the keys' linear colours; the VDB's grids all import, and `density` renders
# as a solid volume; the compositor's Cryptomatte node picks keys by name. Skips (exit 77) where Blender is not installed.
#   blender_import_test.sh SOFTVDB
set -u
softvdb=$(realpath "$1")
blender=$(command -v blender) || { echo "skipped: blender is not installed (apt-get install blender)"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

# Two lone spheres far apart, each its own colour, and a blend between two
# more: the lone ones must come back as their key colours.
cat >colours.yaml <<'EOF'
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: sphere, center: [0, 0, 0], radius: 3, color: [0.9, 0.1, 0.05]}
  - {shape: sphere, center: [20, 0, 0], radius: 3, color: [0.05, 0.3, 0.8]}
  - {shape: sphere, center: [0, 20, 0], radius: 3, color: [0.2, 0.7, 0.1]}
  - {shape: sphere, center: [3, 20, 0], radius: 3, color: [0.9, 0.9, 0.2]}
EOF
"$softvdb" mesh colours.yaml -o colours.obj -q || exit 1
"$softvdb" mesh colours.yaml -o colours.ply -q || exit 1

cat >read.py <<'EOF'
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
EOF

status=0
check() {  # FILE NAME EXPECTED_RGB TOLERANCE
    local line
    line=$(grep "^KEY $2 " "$work/$1.log")
    if [ -z "$line" ]; then echo "FAIL: $1: Blender read no colours for $2"; status=1; return; fi
    python3 - "$line" "$3" "$4" <<'EOF' || status=1
import sys
fields = sys.argv[1].split()
count, got = int(fields[2]), [float(x) for x in fields[3:6]]
want, tol = [float(x) for x in sys.argv[2].split(",")], float(sys.argv[3])
worst = max(abs(g - w) for g, w in zip(got, want))
print(f"{fields[1]}: {count} vertices, mean {got}, expected {want}, |Δ| {worst:.5f} (≤ {tol})")
if count < 100 or worst > tol:
    print("FAIL")
    sys.exit(1)
EOF
}
for file in colours.obj colours.ply; do
    "$blender" -b --factory-startup --python read.py -- "$work/$file" >"$work/$file.log" 2>&1
    if ! grep -q "^ATTRIBUTES 1" "$work/$file.log"; then
        echo "FAIL: $file: Blender imported no colour attribute"; tail -20 "$work/$file.log"; status=1; continue
    fi
    # OBJ: 4-digit sRGB floats; PLY: one sRGB byte, up to 0.5/255 in sRGB,
    # which the decoding's slope (at most 2.2 below 1) makes 0.0043 linear.
    tolerance=$([ "$file" = colours.obj ] && echo 0.0005 || echo 0.0045)
    check "$file" red 0.9,0.1,0.05 "$tolerance"
    check "$file" blue 0.05,0.3,0.8 "$tolerance"
done

# The VDB: Blender reads every grid with its type, and a Cycles render of
# `density` as a volume is solid where the body is and empty beside it.
# Two frames of the scene, the first key moving, for the velocity grid.
{
    echo "frames:"
    echo "  list:"
    for f in 0 1; do
        echo "    - frame: $f"
        echo "      keys:"
        sed -n 's/^  - {shape: sphere, center: \[0, 0, 0\]/  - {shape: sphere, center: ['"$f"', 0, 0]/; /^  - {shape/p' colours.yaml | sed 's/^/      /'
    done
} >moving.yaml
"$softvdb" vdb moving.yaml --frame 0 -o colours.vdb --grids field,surface,density,Cd,v -q || exit 1
cat >volume.py <<'EOF2'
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
EOF2
cat >alpha.py <<'EOF2'
import bpy, sys
path = sys.argv[sys.argv.index("--") + 1]
image = bpy.data.images.load(path)
w, h = image.size
px = image.pixels[:]
alpha = lambda x, y: px[4 * (y * w + x) + 3]
print("ALPHA", f"{alpha(w // 2, h // 2):.4f}", f"{alpha(1, 1):.4f}")
EOF2
"$blender" -b --factory-startup --python volume.py -- "$work/colours.vdb" "$work/volume.png" >"$work/volume.log" 2>&1
grids=$(grep '^GRIDS ' "$work/volume.log")
if [ "$grids" != "GRIDS Cd:VECTOR_FLOAT density:FLOAT field:FLOAT surface:FLOAT v:VECTOR_FLOAT" ]; then
    echo "FAIL: Blender's grids: ${grids:-none}"; tail -20 "$work/volume.log"; status=1
else
    echo "Blender reads ${grids#GRIDS }"
fi
"$blender" -b --factory-startup --python alpha.py -- "$work/volume.png" >"$work/alpha.log" 2>&1
read -r _ centre corner < <(grep '^ALPHA ' "$work/alpha.log")
echo "density rendered in Cycles: alpha ${centre:-?} on the body, ${corner:-?} beside it"
python3 -c "import sys; c, k = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if c > 0.99 and k < 0.01 else 1)" \
    "${centre:-0}" "${corner:-1}" || { echo "FAIL: the density volume is not solid on the body and empty beside it"; status=1; }

# Cryptomatte: Blender's compositor picks each key by its name out of a
# render's CryptoKey layer, and the two mattes add up to the coverage.
cat >pair.yaml <<'EOF2'
keys:
  - {shape: sphere, center: [-3, 0, 0], radius: 8, color: [0.9, 0.1, 0.05], id: red}
  - {shape: sphere, center: [3, 0, 0], radius: 8, color: [0.05, 0.3, 0.8], id: blue}
camera: {position: [0, 0, 40], look_at: [0, 0, 0], fov: 30, resolution: [128, 72]}
render: {samples: 4, passes: [cryptomatte]}
EOF2
covered=$("$softvdb" render pair.yaml -o pair.exr 2>/dev/null | grep -o '[0-9.]*% covered' | grep -o '^[0-9.]*')
cat >matte.py <<'EOF2'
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
EOF2
red=$("$blender" -b --factory-startup --python matte.py -- "$work/pair.exr" red 2>&1 | grep '^MATTE' | awk '{print $3}')
blue=$("$blender" -b --factory-startup --python matte.py -- "$work/pair.exr" blue 2>&1 | grep '^MATTE' | awk '{print $3}')
echo "Cryptomatte in Blender: red ${red:-?}, blue ${blue:-?} of the pixels; softvdb covered ${covered:-?}%"
python3 -c "
import sys
r, b, c = (float(x) for x in sys.argv[1:])
sys.exit(0 if r > 0.05 and b > 0.05 and abs(r + b - c / 100) < 0.002 else 1)" "${red:-0}" "${blue:-0}" "${covered:-100}" \
    || { echo "FAIL: Blender's Cryptomatte mattes do not pick the keys or do not add up to the coverage"; status=1; }
exit $status
