#!/usr/bin/env bash
# One check for each defect a probe of the command line found (fuzzers,
# sanitizers, hostile inputs, full disks), named after it; each failed on
# the code before the fix. Usage: hardening_test.sh SOFTVDB SCENES_DIR
set -u
softvdb=$(realpath "$1")
scenes=$(realpath "$2")
work=$(mktemp -d)
full=$work/full
cleanup() { mountpoint -q "$full" 2>/dev/null && umount "$full"; rm -rf "$work"; }
trap cleanup EXIT
cd "$work" || exit 1
passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

# refused NAME PATTERN ARGS...: exit 1 within 60 s, exactly one stderr line,
# 'softvdb: error: ' and PATTERN in it, no output file left behind.
refused() {
    local name=$1 pattern=$2; shift 2
    local err code
    err=$(timeout 60 "$softvdb" "$@" 2>&1 >/dev/null)
    code=$?
    if [ "$code" -ne 1 ]; then fail "$name: exit $code: $err"; return; fi
    if [ "$(printf '%s\n' "$err" | grep -c .)" -ne 1 ]; then fail "$name: not one line: $err"; return; fi
    if ! grep -q "^softvdb: error: .*$pattern" <<<"$err"; then fail "$name: $err"; return; fi
    if ls "$work" | grep -q '\.tmp-'; then fail "$name: a temporary file is left"; return; fi
    pass
}

key() { printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 4%s}\n' "$1" >"$2"; }

# --- high ---------------------------------------------------------------
# A full disk gave a truncated VDB, exit 0 and "wrote ...".
mkdir -p "$full"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=1m tmpfs "$full" 2>/dev/null; then
    refused full_disk_truncated_vdb "No space left on device" vdb "$scenes/large.yaml" -o "$full/l.vdb"
    if [ -n "$(ls -A "$full")" ]; then fail "full_disk_truncated_vdb: left $(ls "$full")"; else pass; fi
    refused full_disk_mesh "No space left on device" mesh "$scenes/large.yaml" -o "$full/l.ply"
    refused full_disk_exr "No space left on device" render "$scenes/large.yaml" -o "$full/l.exr"
    head -c 700000 /dev/zero >"$full/filler"  # the crawl (0.9 MB) no longer fits
    refused full_disk_worm_write_reason "No space left on device" worm -o "$full/crawl.yaml"
    rm -f "$full/filler"
    if [ -n "$(ls -A "$full")" ]; then fail "full disk: files left: $(ls "$full")"; else pass; fi
    umount "$full"
else
    echo "SKIP part: a 1 MiB tmpfs cannot be mounted here (needs root), so the full-disk checks do not run"
fi

# The memory guard wrapped to 0: info said "at most 0 MiB", the allocation ran.
printf 'keys:\n  - {shape: sphere, center: [16777216, 0, 0], radius: 16777215}\n' >huge.yaml
info=$("$softvdb" info huge.yaml --voxel-size 1 2>&1)
if grep -q 'at most 0 MiB' <<<"$info" || ! grep -q 'e+[0-9]* MiB for the full field' <<<"$info"; then
    fail "memory_guard_wraps_to_zero: $info"; else pass; fi
refused memory_guard_wraps_to_zero_refused "GiB.*raise --voxel-size or --max-memory" vdb huge.yaml --voxel-size 1 -o huge.vdb

# The guard underestimated many small keys (per-key grids' internal nodes).
python3 - <<'PY' >small10k.yaml 2>/dev/null || awk 'BEGIN { srand(1); print "keys:"; for (i = 0; i < 10000; i++) printf "  - {shape: sphere, center: [%.3f, %.3f, %.3f], radius: 0.6}\n", rand()*400-200, rand()*400-200, rand()*400-200 }' >small10k.yaml
import random
random.seed(1)
print("keys:")
for i in range(10000):
    print("  - {shape: sphere, center: [%.3f, %.3f, %.3f], radius: 0.6}" % tuple(random.uniform(-200, 200) for _ in range(3)))
PY
estimate=$("$softvdb" info small10k.yaml --voxel-size 0.1 | sed -n 's/.*at most \([0-9.e+]*\) MiB for the full field.*/\1/p')
if awk -v e="$estimate" 'BEGIN { exit !(e > 300) }'; then pass; else fail "memory_guard_small_keys: estimate $estimate MiB"; fi
refused memory_guard_small_keys_refused "GiB.*--max-memory" vdb small10k.yaml --voxel-size 0.1 --grids field --max-memory 0.25 -o s.vdb

# worm hung forever in the ground-contact search.
printf 'ring: {size: 1e307}\n' >ring_size.rig.yaml
refused worm_hang_ring_size "ring.size: must be between" worm ring_size.rig.yaml -o c.yaml
printf 'segments: [[1e-320, 1, 1], [1, 1, 1]]\n' >denormal.rig.yaml
refused worm_hang_denormal_segment "segments\[0\]\[0\]: must be > 0\|segments\[0\]\[0\]: must be between" worm denormal.rig.yaml -o c.yaml

# worm was OOM-killed from a 26-byte rig.
printf 'ring: {count: 1000000000}\n' >ring_count.rig.yaml
refused worm_oom_ring_count "ring.count: must be at most 64" worm ring_count.rig.yaml -o c.yaml

# --- medium -------------------------------------------------------------
# worm wrote NaN axes and exited 0 ("compress by 131%").
printf 'max_step_fraction: 0.9\nstep_length: 60\n' >nan.rig.yaml
refused worm_nan_axes "step_length: a step of 60 would compress segment 1 past its length" worm nan.rig.yaml -o c.yaml

# Silent wrong geometry far from the origin.
printf 'keys:\n  - {shape: sphere, center: [1e9, 0, 0], radius: 10}\n' >far.yaml
refused far_from_origin_mesh "float coordinates are .* apart" mesh far.yaml --voxel-size 1 -o far.obj
refused far_from_origin_render "float coordinates are .* apart" render far.yaml --voxel-size 1 -o far.exr

# Unbounded reading and work.
refused dev_zero_scene "/dev/zero: is a character device, not a scene file" info /dev/zero
head -c 70000000 /dev/zero | tr '\0' ' ' >big.yaml
refused scene_past_the_cap "larger than the 64 MiB" info big.yaml
rm -f big.yaml
{
    printf 'frames:\n  list:\n    - frame: 0\n      keys: &all ['
    for i in $(seq 1 3000); do printf '{shape: sphere, center: [%d, 0, 0], radius: 1}, ' "$i"; done
    printf '{shape: sphere, center: [0, 0, 0], radius: 1}]\n'
    for f in $(seq 1 4000); do printf '    - {frame: %d, keys: *all}\n' "$f"; done
} >alias.yaml
start=$SECONDS
refused alias_expansion "frames.list: holds .* keys over its 4001 frames" info alias.yaml
[ $((SECONDS - start)) -lt 20 ] && pass || fail "alias_expansion: took $((SECONDS - start)) s"
printf 'render: {ambient_occlusion: 1000000000}\nkeys: []\n' >ao.yaml
refused ambient_occlusion_1e9 "render.ambient_occlusion: must be at most 256" info ao.yaml
printf 'frame_rate: 100000\n' >rate.rig.yaml
refused frame_rate_100000 "frame_rate: must be between" worm rate.rig.yaml -o c.yaml
key "" sphere.yaml
refused image_20000_squared "image would need about .* GiB.*lower --resolution or raise --max-memory" render sphere.yaml --resolution 20000x20000 --max-memory 4 -o big.exr
refused image_65536_squared "image would need about .* GiB" render sphere.yaml --resolution 65536x65536 -o big.exr
refused samples_past_the_frame_cap "camera samples, more than" render sphere.yaml --resolution 65536x65536 --samples 4096 --max-memory 1000 -o big.exr

# --- low ----------------------------------------------------------------
# Non-finite results let through: denormal sizes, blobbiness, a weight of 1e308.
key "" d.yaml; sed -i 's/radius: 4/radius: 5e-324/' d.yaml
refused denormal_radius "keys\[0\].radius: must be between 1e-06 and 1e+09" mesh d.yaml -o d.obj
printf 'keys:\n  - {shape: superellipsoid, center: [0, 0, 0], axes: [1, 1, 1], kernel: blinn, blobbiness: 5e-324}\n' >b.yaml
refused denormal_blobbiness "keys\[0\].blobbiness: must be between" mesh b.yaml -o b.obj
key ", weight: 1e308" w.yaml
refused weight_1e308 "keys\[0\].weight: must be at most 1e6" render w.yaml -o w.exr

# Errors over several lines: values and paths echoed raw.
printf 'keys:\n  - {shape: "sph\\nere\\e[31m", center: [0, 0, 0], radius: 1}\n' >nl.yaml
refused newline_in_value "unknown shape 'sph\\\\nere\\\\x1b\[31m'" info nl.yaml

# Unclear messages.
python3 -c "print('keys: ' + '['*5000 + ']'*5000)" >deep.yaml 2>/dev/null || { printf 'keys: '; for i in $(seq 5000); do printf '['; done; for i in $(seq 5000); do printf ']'; done; echo; } >deep.yaml
refused deep_nesting_names_depth "nest 5000 levels deep here, more than the 64" info deep.yaml
printf 'steps: 1e9\n' >steps.rig.yaml
refused steps_1e9 "steps: must be at most 10000" worm steps.rig.yaml -o c.yaml
printf 'frame_rate: 1e300\n' >rate2.rig.yaml
refused frame_rate_1e300 "frame_rate: must be between" worm rate2.rig.yaml -o c.yaml
err=$("$softvdb" info sphere.yaml --threads -1 2>&1)
if [ ${#err} -lt 200 ] && grep -q "threads: must be 0 (all cores) or more, got -1" <<<"$err"; then pass; else fail "threads_minus_one: $err"; fi

# -o equal to the input overwrote the scene or the rig.
printf 'steps: 1\n' >self.rig.yaml
refused output_is_the_rig "is the rig itself" worm self.rig.yaml -o self.rig.yaml
grep -q '^steps: 1$' self.rig.yaml && pass || fail "output_is_the_rig: the rig was changed"

# --- as a new user meets it --------------------------------------------
err=$("$softvdb" rendr sphere.yaml -o x.exr 2>&1); code=$?
[ "$code" -eq 2 ] && grep -q "unknown command 'rendr' (did you mean render?)" <<<"$err" && pass || fail "misspelt_subcommand: $code $err"
err=$("$softvdb" render sphere.yaml -o x.exr --sample 4 2>&1); code=$?
[ "$code" -eq 2 ] && grep -q "unknown option '--sample' (did you mean --samples?)" <<<"$err" && pass || fail "misspelt_option: $code $err"
refused worm_json_output "worm writes a YAML scene: name the output .yaml" worm -o c.json
[ ! -e c.json ] && pass || fail "worm_json_output: c.json written"
key ", color: [255, 128, 0]" c255.yaml
err=$("$softvdb" info c255.yaml 2>&1 >/dev/null)
grep -q "^softvdb: warning: c255.yaml:2:.*keys\[0\].color: components above 1 look like 0–255" <<<"$err" && pass || fail "colour_0_255_warning: $err"
printf 'keys:\n\t- {shape: sphere, center: [0, 0, 0], radius: 1}\n' >tab.yaml
refused yaml_tab_hint "indented with a tab: YAML indents with spaces only" info tab.yaml
out=$("$softvdb" render sphere.yaml --resolution 16x9 --samples 1 -o one.exr 2>/dev/null)
grep -q "16x9, 1 sample per pixel" <<<"$out" && pass || fail "plural_samples: $out"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
