#!/usr/bin/env bash
# Turns a softvdb EXR into an sRGB PNG over a grey background, for looking at.
# Usage: bench/preview.sh IN.exr OUT.png
set -euo pipefail
size=$(iinfo "$1" | sed -n 's/.*: *\([0-9]*\) x *\([0-9]*\),.*/\1x\2/p')
oiiotool --pattern constant:color=0.18,0.18,0.2,1 "$size" 4 "$1" --ch R,G,B,A --swap --over \
    --colorconvert linear sRGB -o "$2"
