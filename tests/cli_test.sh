#!/usr/bin/env bash
# The command line as a user meets it: exit codes, the one-line error, outputs
# written whole or not at all, frame patterns. Usage: cli_test.sh SOFTVDB SCENES_DIR
set -u
softvdb=$1
scenes=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

check() {  # check NAME CONDITION-COMMAND...
    local name=$1; shift
    if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $name"; fi
}

# expect_error NAME PATTERN ARGS...: non-zero exit, one 'softvdb: error:' line matching PATTERN.
expect_error() {
    local name=$1 pattern=$2; shift 2
    local err
    err=$("$softvdb" "$@" 2>&1 >/dev/null)
    local code=$?
    if [ "$code" -ne 0 ] && grep -q "^softvdb: error: .*$pattern" <<<"$err"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1)); echo "FAIL: $name (exit $code): $err"
    fi
}

# Success paths.
check "version" bash -c "'$softvdb' --version | grep -q '^softvdb [0-9]'"
check "help" bash -c "'$softvdb' --help | grep -q 'info'"
check "info" bash -c "'$softvdb' info '$scenes/superellipsoid.yaml' | grep -q 'key-voxel evaluations'"
check "mesh obj" "$softvdb" mesh "$scenes/superellipsoid.yaml" --voxel-size 1 -o "$work/a.obj" -q
check "obj has faces" grep -q '^f ' "$work/a.obj"
check "mesh ply" "$softvdb" mesh "$scenes/cylinder.yaml" --voxel-size 1 -o "$work/a.ply" -q
check "ply header" bash -c "head -c 3 '$work/a.ply' | grep -q ply"
check "vdb" "$softvdb" vdb "$scenes/pair_negative.yaml" --voxel-size 1 -o "$work/a.vdb" -q --threads 1
check "key file" "$softvdb" mesh "$scenes/thesis_pair.key" --voxel-size 1 -o "$work/k.obj" -q
check "mesh reports closed" bash -c "'$softvdb' mesh '$scenes/superellipsoid.yaml' --voxel-size 1 -o '$work/b.obj' | grep -q 'closed'"
check "frame pattern" bash -c "'$softvdb' mesh '$scenes/superellipsoid.yaml' --voxel-size 1 -o '$work/f_####.obj' -q && test -f '$work/f_0000.obj'"
check "a '#' in a folder's name is not the frame pattern" bash -c "mkdir -p '$work/take#2' && '$softvdb' mesh '$scenes/superellipsoid.yaml' --voxel-size 1 -o '$work/take#2/f_####.obj' -q && test -f '$work/take#2/f_0000.obj'"
check "render" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 -o "$work/a.exr" -q
check "exr written" test -s "$work/a.exr"
check "render piz" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 --compression piz -o "$work/p.exr" -q
check "render mesh" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 --surface mesh --samples 2 -o "$work/m.exr" -q
check "render exact" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 --surface exact --samples 2 -o "$work/x.exr" -q
check "render direct (the exact march's old name)" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 --surface direct --samples 2 -o "$work/x2.exr" -q
check "render guided" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 --surface guided --samples 2 -o "$work/g.exr" -q
# The default (auto) says which route it took: a guide for a few keys of
# any shape, the exact march for a crowd of round ones (a particle frame).
check "render auto guides many rays on a few keys" bash -c "'$softvdb' render '$scenes/pair_positive.yaml' --voxel-size 1 --resolution 480x270 --samples 4 -o '$work/d1.exr' | grep -q 'exact hits guided by [0-9]* triangles'"
check "render auto marches few rays on a few keys" bash -c "'$softvdb' render '$scenes/pair_positive.yaml' --voxel-size 1 --resolution 64x36 --samples 2 -o '$work/d1.exr' | grep -q 'exact march over [0-9]* surface regions'"
check "render auto marches particles" bash -c "'$softvdb' render '$scenes/../tests/data/particles/double_dam_break_frame_01_4732_particles.vtk' --particle-radius 0.025 --resolution 64x36 --samples 1 -o '$work/d2.exr' | grep -q 'exact march over [0-9]* surface regions'"
check "render --surface auto" "$softvdb" render "$scenes/pair_positive.yaml" --voxel-size 1 --resolution 64x36 --surface auto --samples 2 -o "$work/d3.exr" -q
if command -v vdb_print >/dev/null; then
    check "vdb_print reads it" bash -c "vdb_print '$work/a.vdb' | grep -q surface"
fi

# Errors: one line, non-zero, no output left behind.
expect_error "missing scene" "cannot open" info "$work/none.yaml"
expect_error "folder as scene" "is a folder" info "$work"
expect_error "missing rig" "cannot open the rig" worm "$work/none.rig.yaml" -o "$work/crawl.yaml"
printf 'step_length: 40\n' >"$work/long.rig.yaml"
expect_error "step too long" "long.rig.yaml:1:14: step_length: step length 40 exceeds the maximum step" worm "$work/long.rig.yaml" -o "$work/crawl.yaml"
check "no crawl after refusal" test ! -e "$work/crawl.yaml"
check "worm seed" "$softvdb" worm -o "$work/seed.yaml" -q
check "crawl scene runs" "$softvdb" mesh "$work/seed.yaml" --frame 13 --voxel-size 2 -o "$work/c13.obj" -q
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 2, colour: [1, 0, 0]}\n' >"$work/typo.yaml"
expect_error "unknown field" "typo.yaml:2:.*keys\[0\].colour: unknown field" mesh "$work/typo.yaml" -o "$work/typo.obj"
check "no output after error" test ! -e "$work/typo.obj"
printf 'keys:\n  - {shape: sphere, center: [0, .nan, 0], radius: 2}\n' >"$work/nan.yaml"
expect_error "nan" "nan.yaml:2:.*center\[1\]: must be a finite number" vdb "$work/nan.yaml" -o "$work/nan.vdb"
printf 'keys:\n  - {shape: superellipsoid, center: [0, 0, 0], axes: [1, 0, 1]}\n' >"$work/zero.yaml"
expect_error "zero axis" "zero.yaml:2:.*axes\[1\]: must be > 0" info "$work/zero.yaml"
printf 'magic: [1]\nkeys: []\n' >"$work/type.yaml"
expect_error "wrong type" "type.yaml:1:8: magic: expected a number" info "$work/type.yaml"
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 10000}\n' >"$work/huge.yaml"
expect_error "terabyte key" "GiB.*--max-memory" vdb "$work/huge.yaml" --voxel-size 0.01 -o "$work/huge.vdb"
check "no output after refusal" test ! -e "$work/huge.vdb"
expect_error "terabyte render" "GiB.*--max-memory" render "$work/huge.yaml" --voxel-size 0.0001 -o "$work/huge.exr"
check "no image after refusal" test ! -e "$work/huge.exr"
check "no temporary left" bash -c "! ls '$work' | grep -q tmp"
expect_error "bad extension" "obj or .ply" mesh "$scenes/superellipsoid.yaml" -o "$work/a.stl"
expect_error "unknown pass" "--passes: unknown pass 'foo' (expected P, albedo" render "$scenes/superellipsoid.yaml" -o "$work/refused.exr" --passes P,foo
expect_error "velocity of a still scene" "the grid v needs an animated scene" vdb "$scenes/superellipsoid.yaml" -o "$work/v.vdb" --grids v
expect_error "grid given twice" "--grids: 'surface' is given twice" vdb "$scenes/superellipsoid.yaml" -o "$work/twice.vdb" --grids surface,field,surface
expect_error "resolution too large" "--resolution must be between 1 and 65536 pixels a side, got 65537x1" render "$scenes/superellipsoid.yaml" -o "$work/wide.exr" --resolution 65537x1
# --passes "" renders the beauty image alone, whatever the scene asks.
sed 's/^keys:/render:\n  passes: [albedo, AO]\nkeys:/' "$scenes/superellipsoid.yaml" >"$work/passes.yaml"
"$softvdb" render "$work/passes.yaml" --resolution 32x18 -q -o "$work/with_passes.exr"
"$softvdb" render "$work/passes.yaml" --resolution 32x18 --passes "" -q -o "$work/no_passes.exr"
check "the scene's passes are written" grep -q "albedo" "$work/with_passes.exr"
check "--passes '' clears them" bash -c "! grep -q albedo '$work/no_passes.exr'"
printf 'frames:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 2, id: a}]}\n    - {frame: 2, keys: [{shape: sphere, center: [0, 0, 0], radius: 2, id: b}]}\n' >"$work/lost.yaml"
expect_error "key lost between frames" "lost.yaml: frame 1's key 'a' is not in frame 2" render "$work/lost.yaml" --frame 1 -o "$work/m.exr" --passes motion
check "no output after a refused pass" test ! -e "$work/refused.exr"
# A key that first appears in the later frame has no motion between the
# two: refused, not left out of a blur that reaches back.
printf 'camera: {position: [10, 6, 12], look_at: [0, 0, 0], resolution: [16, 9]}\nframes:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 4, id: a}]}\n    - {frame: 2, keys: [{shape: sphere, center: [1, 0, 0], radius: 4, id: a}, {shape: sphere, center: [0, 3, 0], radius: 4, id: b}]}\n' >"$work/grow.yaml"
expect_error "key new in the later frame" "grow.yaml: frame 2's key 'b' is not in frame 1" render "$work/grow.yaml" --frame 2 --shutter -0.01,0 -o "$work/grow.exr"
expect_error "vdb extension" "must be a .vdb" vdb "$scenes/superellipsoid.yaml" -o "$work/a.obj"
expect_error "missing folder" "does not exist" mesh "$scenes/superellipsoid.yaml" --voxel-size 1 -o "$work/no/a.obj"
expect_error "negative voxel size" "voxel" info "$scenes/superellipsoid.yaml" --voxel-size -1
expect_error "frame range of a still scene" "not animated" info "$scenes/superellipsoid.yaml" --frames 3-4
for junk in 1e3 2.9 1,5 1-2x; do
    expect_error "--frames $junk" "--frames: expected A-B (e.g. 1-24) or one frame number, got '$junk'" info "$scenes/superellipsoid.yaml" --frames "$junk"
done
expect_error "usage" "" mesh "$scenes/superellipsoid.yaml"
expect_error "render extension" "must be an .exr" render "$scenes/superellipsoid.yaml" -o "$work/a.png"
# Extensions in any case, as for meshes.
check "upper-case .VDB" "$softvdb" vdb "$scenes/superellipsoid.yaml" --voxel-size 0.5 -q -o "$work/upper.VDB"
check "upper-case .EXR" "$softvdb" render "$scenes/superellipsoid.yaml" --resolution 16x9 -q -o "$work/upper.EXR"
expect_error "bad resolution" "WIDTHxHEIGHT" render "$scenes/superellipsoid.yaml" --resolution 64 -o "$work/b.exr"
expect_error "zero resolution" "--resolution must be between 1 and 65536 pixels a side, got 0x10" render "$scenes/superellipsoid.yaml" --resolution 0x10 -o "$work/b.exr"
expect_error "threads out of range" "--threads: cannot read '99999999999' as a value of this option" info "$scenes/superellipsoid.yaml" --threads 99999999999
expect_error "still scene, another frame" "superellipsoid.yaml is not animated: its one frame is 0, not 5" mesh "$scenes/superellipsoid.yaml" --frame 5 -o "$work/b.ply"
# Past the file-size limit a write fails with the file named (SIGXFSZ is
# ignored, so write returns EFBIG), and no output or temporary is left.
mkdir -p "$work/fsize"
err=$(ulimit -f 64; "$softvdb" mesh "$scenes/large.yaml" --voxel-size 0.1 -q -o "$work/fsize/big.ply" 2>&1)
code=$?
if [ "$code" -eq 1 ] && [ "$err" = "softvdb: error: cannot write $work/fsize/big.ply: File too large" ] && [ -z "$(ls -A "$work/fsize")" ]; then
    passed=$((passed + 1))
else
    failed=$((failed + 1)); echo "FAIL: file-size limit (exit $code): $err; left: $(ls -A "$work/fsize")"
fi
printf 'v/1\001\000\000\000' >"$work/frame.exr"
expect_error "an image as a scene" "frame.exr: is an OpenEXR image, not a scene" info "$work/frame.exr"
printf 'magic: 0.5\nke\000ys: []\n' >"$work/nul.yaml"
expect_error "binary bytes in a scene" "nul.yaml: is binary data, not a scene" info "$work/nul.yaml"
printf 'frames:\n  rate: 1e300\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 2, id: a}]}\n    - {frame: 2, keys: [{shape: sphere, center: [1, 0, 0], radius: 2, id: a}]}\n' >"$work/rate.yaml"
# An empty value is refused where "" means nothing (--passes "" means no
# passes), and --opt= is the option with an empty value.
expect_error "empty resolution" "--resolution: an empty value; give one, or leave the option out" render "$scenes/superellipsoid.yaml" --resolution "" -o "$work/b.exr"
expect_error "empty frames" "--frames: an empty value" info "$scenes/superellipsoid.yaml" --frames ""
expect_error "resolution=" "--resolution: an empty value" render "$scenes/superellipsoid.yaml" --resolution= -q -o "$work/b.exr"
check "--passes= is no passes" "$softvdb" render "$scenes/superellipsoid.yaml" --passes= --samples 1 --resolution 16x9 -q -o "$work/nopass.exr"
expect_error "empty partition" "--partition: an empty value" farm render "$scenes/superellipsoid.yaml" --partition "" -o "$work/f_####.exr" --dry-run
expect_error "help after --" "farm: --help after -- would print render's help in every task" farm render "$scenes/superellipsoid.yaml" -o "$work/f_####.exr" --dry-run -- --help
expect_error "rate out of range" "rate.yaml:2:9: frames.rate: must be between 0.001 and 1000" info "$work/rate.yaml"
# A camera that double and Embree's float rays cannot hold is refused at
# its field (Embree aborted at 1e20; a narrow view from 1e16 never ended).
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 4}\ncamera:\n  position: [1e20, 6, 12]\n  look_at: [0, 0, 0]\n' >"$work/far_camera.yaml"
expect_error "far camera" "far_camera.yaml:4:13: camera.position: each coordinate must be within ±1e+12, got 1e+20" render "$work/far_camera.yaml" -o "$work/far.exr"
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 4}\ncamera: {position: [10, 6, 12], look_at: [0, 0, 0], fov: 1e-20}\n' >"$work/narrow.yaml"
expect_error "narrow fov" "narrow.yaml:3:.*camera.fov: must be at least 0.001 and below 180 degrees" render "$work/narrow.yaml" -o "$work/far.exr"
printf 'camera: {position: [10, 6, 12], look_at: [0, 0, 0], resolution: [16, 9]}\nframes:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 4, id: a}], camera: {position: [10, 0, 0], look_at: [-10, 0, 0]}}\n    - {frame: 2, keys: [{shape: sphere, center: [0, 0, 0], radius: 4, id: a}], camera: {position: [-10, 0, 0], look_at: [10, 0, 0]}}\n' >"$work/camswap.yaml"
expect_error "blended camera" "camswap.yaml: frame 1, shutter time 1.5: the camera blended between the frames around it: camera: look_at must differ from position" render "$work/camswap.yaml" --frames 1 --shutter 0,1 --samples 1 -o "$work/cs_####.exr"
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1e-6}\n' >"$work/tiny_key.yaml"
check "a key below the finest voxel size is told to scale up, not given a voxel size the reader refuses" \
    bash -c "'$softvdb' info '$work/tiny_key.yaml' 2>&1 >/dev/null | grep -q 'which even the finest voxel size, 2e-05, hardly resolves; scale the scene up'"
printf 'keys:\n  - {shape: sphere, center: [1e8, 0, 0], radius: 4}\n' >"$work/far_key.yaml"
check "info names the precision refusal of a far key" bash -c "'$softvdb' info '$work/far_key.yaml' | grep -q '^precision   refused: .*far_key.yaml:2: the key reaches 1e+08 units from the origin'"
expect_error "farm's own -o, joined" "farm: -o is set by farm itself" farm render "$scenes/superellipsoid.yaml" -o "$work/f_####.exr" --dry-run -- -ox.exr
# Numbers are decimal: CLI11's strtod would take an empty value and hex.
expect_error "empty voxel size" "--voxel-size: expected a decimal number, got ''" mesh "$scenes/superellipsoid.yaml" --voxel-size "" -o "$work/b.ply"
expect_error "hex voxel size" "--voxel-size: expected a decimal number, got '0x0.1p0'" mesh "$scenes/superellipsoid.yaml" --voxel-size 0x0.1p0 -o "$work/b.ply"
expect_error "hex threads" "--threads: expected a decimal number, got '0x2'" info "$scenes/superellipsoid.yaml" --threads 0x2
expect_error "empty samples" "--samples: expected a decimal number, got ''" render "$scenes/superellipsoid.yaml" --samples "" -o "$work/b.exr"
expect_error "zero samples" "--samples: must be between 1 and 4096, got 0" render "$scenes/superellipsoid.yaml" --samples 0 -o "$work/b.exr"
# A key whose surface cells alone pass the memory limit: info says the band is not counted, not 0 leaves.
printf 'voxel_size: 0.001\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1000}\n' >"$work/tb.yaml"
if "$softvdb" info "$work/tb.yaml" | grep -q '^band        not counted'; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: info of a band too large to count"; fi
expect_error "bad surface" "surface" render "$scenes/superellipsoid.yaml" --surface nurbs -o "$work/c.exr"
expect_error "bad compression" "compression" render "$scenes/superellipsoid.yaml" --compression jpeg -o "$work/c.exr"
# The scene's export mapping does what --up and --velocity-unit do, and they
# override it. Same file name in two folders: the VDB's metadata names it.
mkdir -p "$work/plain" "$work/mapped"
printf 'voxel_size: 0.5\nframes:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 3, id: a}]}\n    - {frame: 2, keys: [{shape: sphere, center: [1, 0, 0], radius: 3, id: a}]}\n' >"$work/plain/moving.yaml"
{ cat "$work/plain/moving.yaml"; echo 'export: {up: z, velocity_unit: frame}'; } >"$work/mapped/moving.yaml"
(cd "$work/plain" && "$softvdb" vdb moving.yaml --frame 1 --grids surface,v --up z --velocity-unit frame -q -o flags.vdb)
(cd "$work/mapped" && "$softvdb" vdb moving.yaml --frame 1 --grids surface,v -q -o scene.vdb)
(cd "$work/mapped" && "$softvdb" vdb moving.yaml --frame 1 --grids surface,v --up y --velocity-unit second -q -o back.vdb)
(cd "$work/plain" && "$softvdb" vdb moving.yaml --frame 1 --grids surface,v -q -o plain.vdb)
check "export mapping = --up z --velocity-unit frame" cmp -s "$work/plain/flags.vdb" "$work/mapped/scene.vdb"
check "--up y --velocity-unit second override the mapping" cmp -s "$work/plain/plain.vdb" "$work/mapped/back.vdb"
# A shutter of 0,0 is the instant: the unblurred bytes, on an animated scene too.
# (Shadows on a ground: each time slice used to take its own share of the samples.)
printf 'frames:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [-2, 2, 0], radius: 4, id: ball}, {shape: cylinder, center: [3, 2, 0], axes: [1, 1, 3], id: rod}]}\n    - {frame: 2, keys: [{shape: sphere, center: [0, 2, 0], radius: 4, id: ball}, {shape: cylinder, center: [3, 2, 0], axes: [1, 1, 3], rotate: [0, 45, 0], id: rod}]}\ncamera: {position: [0, 6, 20], look_at: [0, 2, 0]}\nground: {}\n' >"$work/anim.yaml"
"$softvdb" render "$work/anim.yaml" --frame 2 --resolution 160x90 --samples 4 -q -o "$work/still.exr"
"$softvdb" render "$work/anim.yaml" --frame 2 --resolution 160x90 --samples 4 --shutter 0,0 -q -o "$work/instant.exr"
check "--shutter 0,0 renders the instant" cmp -s "$work/still.exr" "$work/instant.exr"
expect_error "dwaa with cryptomatte" "dwaa compression is lossy .* would corrupt the cryptomatte pass" render "$scenes/superellipsoid.yaml" --passes cryptomatte --compression dwaa --resolution 32x18 -o "$work/d.exr"
expect_error "dwaa with P" "would corrupt the P pass" render "$scenes/superellipsoid.yaml" --passes P --compression dwaa --resolution 32x18 -o "$work/d.exr"
check "no EXR after a dwaa refusal" test ! -e "$work/d.exr"
expect_error "a negative frame" "frame numbers are 0 or more, got -1" mesh "$scenes/superellipsoid.yaml" --frame -1 -o "$work/n_####.obj"
check "the mapping changes the VDB" bash -c "! cmp -s '$work/plain/plain.vdb' '$work/mapped/scene.vdb'"
"$softvdb" mesh "$work/plain/moving.yaml" --frame 1 --up z -q -o "$work/flags.ply"
"$softvdb" mesh "$work/mapped/moving.yaml" --frame 1 --velocity-unit second -q -o "$work/scene.ply"
check "mesh: export.up = --up z" cmp -s "$work/flags.ply" "$work/scene.ply"
"$softvdb" render "$work/plain/moving.yaml" --frame 1 --resolution 32x24 --passes P --up z -q -o "$work/flags.exr"
"$softvdb" render "$work/mapped/moving.yaml" --frame 1 --resolution 32x24 --passes P -q -o "$work/scene.exr"
"$softvdb" render "$work/plain/moving.yaml" --frame 1 --resolution 32x24 --passes P -q -o "$work/plain.exr"
check "render: export.up = --up z" cmp -s "$work/flags.exr" "$work/scene.exr"
check "render: export.up turns P" bash -c "! cmp -s '$work/flags.exr' '$work/plain.exr'"
printf 'keys: []\nexport: {up: x}\n' >"$work/up_x.yaml"
expect_error "bad export.up" "up_x.yaml:2:14: export.up: expected y or z" info "$work/up_x.yaml"

"$softvdb" frobnicate >/dev/null 2>&1
check "unknown command exits 2" test $? -eq 2

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
