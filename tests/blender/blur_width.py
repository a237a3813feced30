"""For blender_recipes_test.sh: per motion-blurred render, the rms width of
its alpha along x, that of the mean of COUNT still renders, and the L1
distance between the two profiles over the mean's mass.
    blender -b --factory-startup --python blur_width.py -- COUNT STILL... BLURRED..."""
import sys

import bpy


def profile(path):
    image = bpy.data.images.load(path)
    w, h = image.size
    alpha = image.pixels[:][3::4]
    return [sum(alpha[y * w + x] for y in range(h)) for x in range(w)]


def rms(p):
    mass = sum(p)
    centre = sum(i * v for i, v in enumerate(p)) / mass
    return (sum((i - centre) ** 2 * v for i, v in enumerate(p)) / mass) ** 0.5


args = sys.argv[sys.argv.index("--") + 1:]
count = int(args[0])
stills = [profile(p) for p in args[1:1 + count]]
mean = [sum(s[i] for s in stills) / count for i in range(len(stills[0]))]
for path in args[1 + count:]:
    blur = profile(path)
    distance = sum(abs(a - b) for a, b in zip(blur, mean)) / sum(mean)
    print("BLUR", path.rsplit("/", 1)[-1], "%.3f" % rms(blur), "%.3f" % rms(mean), "%.4f" % distance)
