"""For blender_import_test.sh: an image's alpha at its centre and near a corner.
    blender -b --factory-startup --python alpha.py -- IMAGE"""
import bpy, sys
path = sys.argv[sys.argv.index("--") + 1]
image = bpy.data.images.load(path)
w, h = image.size
px = image.pixels[:]
alpha = lambda x, y: px[4 * (y * w + x) + 3]
print("ALPHA", f"{alpha(w // 2, h // 2):.4f}", f"{alpha(1, 1):.4f}")
