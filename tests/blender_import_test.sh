#!/usr/bin/env bash
# softvdb's exports opened in Blender (3.4, headless), as a user takes them
# into a DCC: the OBJ and PLY import with their vertex colours, read back as
# the keys' linear colours; the VDB's grids all import, and `density` renders
# as a solid volume; the compositor's Cryptomatte node picks keys by name. Skips (exit 77) where Blender is not installed.
# The Blender side of each is a recipe in examples/blender/.
#   blender_import_test.sh SOFTVDB SOURCE_DIR
set -u
softvdb=$(realpath "$1")
source_dir=$(realpath "$2")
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
    "$blender" -b --factory-startup --python "$source_dir/examples/blender/mesh_colours.py" -- "$work/$file" >"$work/$file.log" 2>&1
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
"$blender" -b --factory-startup --python "$source_dir/examples/blender/volume_density.py" -- "$work/colours.vdb" "$work/volume.png" >"$work/volume.log" 2>&1
grids=$(grep '^GRIDS ' "$work/volume.log")
if [ "$grids" != "GRIDS Cd:VECTOR_FLOAT density:FLOAT field:FLOAT surface:FLOAT v:VECTOR_FLOAT" ]; then
    echo "FAIL: Blender's grids: ${grids:-none}"; tail -20 "$work/volume.log"; status=1
else
    echo "Blender reads ${grids#GRIDS }"
fi
"$blender" -b --factory-startup --python "$source_dir/tests/blender/alpha.py" -- "$work/volume.png" >"$work/alpha.log" 2>&1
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
red=$("$blender" -b --factory-startup --python "$source_dir/examples/blender/cryptomatte.py" -- "$work/pair.exr" red 2>&1 | grep '^MATTE' | awk '{print $3}')
blue=$("$blender" -b --factory-startup --python "$source_dir/examples/blender/cryptomatte.py" -- "$work/pair.exr" blue 2>&1 | grep '^MATTE' | awk '{print $3}')
echo "Cryptomatte in Blender: red ${red:-?}, blue ${blue:-?} of the pixels; softvdb covered ${covered:-?}%"
python3 -c "
import sys
r, b, c = (float(x) for x in sys.argv[1:])
sys.exit(0 if r > 0.05 and b > 0.05 and abs(r + b - c / 100) < 0.002 else 1)" "${red:-0}" "${blue:-0}" "${covered:-100}" \
    || { echo "FAIL: Blender's Cryptomatte mattes do not pick the keys or do not add up to the coverage"; status=1; }
exit $status
