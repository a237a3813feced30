"""For blender_recipes_test.sh: the width and height in pixels where alpha
exceeds 0.02, in the left half (the moving key) and the right half (the still
one) of an RGBA image.
    blender -b --factory-startup --python extents.py -- IMAGE"""
import sys

import bpy

image = bpy.data.images.load(sys.argv[sys.argv.index("--") + 1])
w, h = image.size
alpha = image.pixels[:][3::4]
for name, x0, x1 in (("moving", 0, w // 2), ("still", w // 2, w)):
    cells = [(x, y) for y in range(h) for x in range(x0, x1) if alpha[y * w + x] > 0.02]
    size = lambda i: (max(c[i] for c in cells) - min(c[i] for c in cells) + 1) if cells else 0
    print("EXTENT", name, size(0), size(1))
