#!/usr/bin/env bash
# The recipes of docs/clients.md (examples/blender/) run in Blender 3.4
# headless and checked by their numbers:
# * orientation: a tall key exported for Blender stands along Blender's z (a
#   VDB and a PLY with --up z, an OBJ with the default --up y through
#   Blender's own y-up conversion), and a PLY left y-up does not;
# * Vector Blur on the motion pass streaks a moving key along its motion and
#   leaves a still one as it was;
# * a volume's motion blur from the v grid matches the mean of still renders
#   shifted along the shutter, with the velocity unit set as the guide says
#   (seconds, or frames from the scene's export mapping), and the wrong unit does
#   not;
# * the PLY's velocities, read into Blender by the recipe, blur the mesh as
#   the shifted stills.
# The matte and colour recipes are checked by blender_import_test.sh.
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

# Vector Blur: a key moving along +x next to a still one.
cat >move.yaml <<'EOF'
camera: {position: [0, 0, 30], look_at: [0, 0, 0], fov: 40, resolution: [160, 90]}
frames:
  list:
    - frame: 1
      keys:
        - {id: moving, shape: sphere, center: [-6, 0, 0], radius: 7, color: [1, 0.3, 0.2]}
        - {id: still, shape: sphere, center: [6, 0, 0], radius: 7, color: [0.2, 0.5, 1]}
    - frame: 2
      keys:
        - {id: moving, shape: sphere, center: [-4, 0, 0], radius: 7, color: [1, 0.3, 0.2]}
        - {id: still, shape: sphere, center: [6, 0, 0], radius: 7, color: [0.2, 0.5, 1]}
EOF
"$softvdb" render move.yaml --frame 1 --passes motion -q -o move.exr
"$blender" -b --factory-startup --python "$source_dir/examples/blender/vector_blur.py" -- \
    "$work/move.exr" 160 90 "$work/blurred.exr" >vector_blur.log 2>&1
"$blender" -b --factory-startup --python "$source_dir/tests/blender/extents.py" -- "$work/blurred.exr" >extents.log 2>&1
read -r _ _ moving_w moving_h < <(grep "^EXTENT moving" extents.log)
read -r _ _ still_w still_h < <(grep "^EXTENT still" extents.log)
echo "Vector Blur: moving key ${moving_w:-?}x${moving_h:-?} px, still key ${still_w:-?}x${still_h:-?} px"
if [ -z "${moving_w:-}" ] || [ -z "${still_w:-}" ] || [ "$still_w" -lt 20 ] || [ $((still_w - still_h)) -gt 1 ] ||
    [ $((still_h - still_w)) -gt 1 ] || [ $((moving_h - still_h)) -gt 1 ] || [ $((moving_w - still_w)) -lt 4 ]; then
    echo "FAIL: Vector Blur does not streak the moving key along x alone, or touches the still one"
    tail -5 vector_blur.log
    failed=1
fi

# A volume's motion blur: 2 units a frame along x (48 a second at 24 fps).
cat >ball.yaml <<'EOF'
voxel_size: 0.2
frames:
  list:
    - frame: 1
      keys: [{id: ball, shape: sphere, center: [0, 0, 0], radius: 6}]
    - frame: 2
      keys: [{id: ball, shape: sphere, center: [2, 0, 0], radius: 6}]
EOF
"$softvdb" vdb ball.yaml --frame 1 --up z --grids density,v -q -o per_second.vdb
# Blender's conventions from the scene itself, as a TD keeps them with the shot.
{ cat ball.yaml; echo 'export: {up: z, velocity_unit: frame}'; } >ball_blender.yaml
"$softvdb" vdb ball_blender.yaml --frame 1 --grids density,v -q -o per_frame.vdb
recipe=$source_dir/examples/blender/volume_motion_blur.py
run_blender() { "$blender" -b --factory-startup --python "$recipe" -- "$@" >>volume.log 2>&1; }
run_blender "$work/per_second.vdb" "$work/seconds.exr" SECOND
run_blender "$work/per_frame.vdb" "$work/frames.exr" FRAME
run_blender "$work/per_second.vdb" "$work/wrong.exr" FRAME
stills=()
for i in 0 1 2 3 4 5 6 7; do # the shutter's frame, centred, in 8 steps
    shift=$(awk -v i="$i" 'BEGIN { printf "%.4f", ((i + 0.5) / 8 - 0.5) * 2 }')
    run_blender "$work/per_second.vdb" "$work/still$i.exr" SECOND "$shift" 0 0
    stills+=("$work/still$i.exr")
done
"$blender" -b --factory-startup --python "$source_dir/tests/blender/blur_width.py" -- 8 "${stills[@]}" \
    "$work/seconds.exr" "$work/frames.exr" "$work/wrong.exr" >blur.log 2>&1
blur_check() { # NAME LIMIT: a distance at most LIMIT (and the same width), or at least -LIMIT
    local line
    line=$(grep "^BLUR $1 " blur.log) || { echo "FAIL: no render of $1"; tail -5 volume.log; failed=1; return; }
    read -r _ _ width reference distance <<<"$line"
    if awk -v w="$width" -v r="$reference" -v d="$distance" -v limit="$2" 'BEGIN {
        ok = limit > 0 ? (d <= limit && w / r > 0.99 && w / r < 1.01) : (d >= -limit)
        exit ok ? 0 : 1 }'; then
        echo "ok: $1: rms width $width px against $reference px for the shifted stills, profile distance $distance"
    else
        echo "FAIL: $1: rms width $width px against $reference px, profile distance $distance (limit $2)"
        failed=1
    fi
}
blur_check seconds.exr 0.05
blur_check frames.exr 0.05
blur_check wrong.exr -0.06 # a velocity per second read as per frame: 24x too far, nearly sharp

# The same ball as a PLY: its vx vy vz read by the recipe into Cycles'
# velocity attribute (per second), blurred as the shifted stills.
"$softvdb" mesh ball.yaml --frame 1 --up z -q -o ball.ply
recipe=$source_dir/examples/blender/ply_velocities.py
run_blender "$work/ball.ply" "$work/mesh_blur.exr"
mesh_stills=()
for i in 0 1 2 3 4 5 6 7; do
    shift=$(awk -v i="$i" 'BEGIN { printf "%.4f", ((i + 0.5) / 8 - 0.5) * 2 }')
    run_blender "$work/ball.ply" "$work/mesh_still$i.exr" "$shift" 0 0
    mesh_stills+=("$work/mesh_still$i.exr")
done
"$blender" -b --factory-startup --python "$source_dir/tests/blender/blur_width.py" -- 8 "${mesh_stills[@]}" \
    "$work/mesh_blur.exr" >blur.log 2>&1
blur_check mesh_blur.exr 0.03
[ "$failed" -eq 0 ]
