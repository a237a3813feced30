#!/usr/bin/env bash
# The recipes of docs/clients.md run in Blender 3.4 headless and checked by
# their numbers: a tall key exported for Blender stands along Blender's z
# (a VDB and a PLY with --up z, an OBJ with the default --up y through
# Blender's own y-up conversion), and a PLY left y-up does not.
# Exits 77 (skipped) where Blender is not installed.
#   blender_recipes_test.sh SOFTVDB SOURCE_DIR
set -u
softvdb=$(realpath "$1")
source_dir=$(realpath "$2")
blender=$(command -v blender) || { echo "SKIP: blender is not installed (apt-get install blender)"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failed=0
printf 'keys:\n  - {shape: cylinder, center: [0, 0, 0], axes: [1, 1, 6], n: 2, frame: {a: [1, 0, 0], b: [0, 0, -1]}}\n' >tall.yaml
"$softvdb" vdb tall.yaml --up z --grids surface -q -o tall_z.vdb
"$softvdb" mesh tall.yaml --up z -q -o tall_z.ply
"$softvdb" mesh tall.yaml -q -o tall_y.obj
"$softvdb" mesh tall.yaml -q -o tall_y.ply
"$blender" -b --factory-startup --python "$source_dir/examples/blender/orientation.py" -- \
    "$work/tall_z.vdb" "$work/tall_z.ply" "$work/tall_y.obj" "$work/tall_y.ply" >blender.log 2>&1
# axis FILE AXIS: the file's largest extent is along AXIS (0 x, 1 y, 2 z).
axis() {
    local line
    line=$(grep "^EXTENT $1 " blender.log) || { echo "FAIL: Blender imported nothing of $1"; tail -5 blender.log; failed=1; return; }
    read -r _ _ x y z <<<"$line"
    local got
    got=$(awk -v x="$x" -v y="$y" -v z="$z" 'BEGIN { print (z >= x && z >= y) ? 2 : (y >= x ? 1 : 0) }')
    if [ "$got" = "$2" ]; then echo "ok: $line"; else echo "FAIL: $line: its length is along axis $got, not $2"; failed=1; fi
}
axis tall_z.vdb 2
axis tall_z.ply 2
axis tall_y.obj 2
axis tall_y.ply 1
[ "$failed" -eq 0 ]
