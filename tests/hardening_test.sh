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
refused far_from_origin_mesh "far.yaml:2: the key reaches .* float coordinates are .* apart" mesh far.yaml --voxel-size 1 -o far.obj
refused far_from_origin_render "far.yaml:2: the key reaches .* float coordinates are .* apart" render far.yaml --voxel-size 1 -o far.exr
# Beyond OpenVDB's index range: the same file:line for every command.
for command in "vdb -o far.vdb" "mesh -o far.obj" "render -o far.exr" "info"; do
    # shellcheck disable=SC2086
    refused "far_beyond_index_range_${command%% *}" "far.yaml:2: the key reaches voxel index 1e+12 along axis x, beyond OpenVDB's coordinate range" $command far.yaml --voxel-size 1e-3
done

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

# --- shared folders (issue: safe in a shared render folder) --------------
# Another user of a world-writable, sticky output folder (as /tmp is) plants
# symlinks and files; root's ordinary runs must not write through them.
as_nobody() { runuser -u nobody -- "$@"; }
if [ "$(id -u)" -eq 0 ] && as_nobody true 2>/dev/null; then
    chmod 755 "$work"
    shared=$work/shared
    mkdir "$shared" && chmod 1777 "$shared"
    printf 'root only\n' >victim && chmod 600 victim
    # The final name planted as a symlink to a file of root's elsewhere.
    as_nobody ln -s "$work/victim" "$shared/out.exr"
    "$softvdb" render sphere.yaml --resolution 32x18 -q -o "$shared/out.exr"
    [ -f "$shared/out.exr" ] && [ ! -L "$shared/out.exr" ] && [ "$(cat victim)" = "root only" ] && pass \
        || fail "planted_symlink_at_output: the render wrote through it"
    # Temporaries of the old naming over a range of PIDs, and symlinks with
    # this output's own temporary prefix (learnt from a writer killed at its
    # fsync): the exclusive create passes them by, the clean-up removes the
    # symlinks without following them.
    for pid in $(seq $(( $$ )) $(( $$ + 400 ))); do as_nobody ln -s "$work/victim" "$shared/v.vdb.tmp-$(hostname)-$pid-0"; done
    (strace -qq -f -o /dev/null -e trace=fsync -e inject=fsync:signal=KILL "$softvdb" vdb sphere.yaml -q -o "$shared/v.vdb"; true) 2>/dev/null
    prefix=$(ls -A "$shared" | sed -n 's/^\(\.softvdb-tmp-[0-9a-f]\{16\}-\)[0-9a-f]\{8\}$/\1/p' | head -1)
    for i in $(seq 0 255); do as_nobody ln -s "$work/victim" "$shared/$prefix$(printf '%08x' "$i")"; done
    "$softvdb" vdb sphere.yaml -q -o "$shared/v.vdb"
    [ "$(cat victim)" = "root only" ] && [ -f "$shared/v.vdb" ] && [ ! -L "$shared/v.vdb" ] && pass \
        || fail "planted_temporary_symlinks: victim or output changed"
    [ -z "$(ls -A "$shared" | grep "^$prefix")" ] && pass || fail "planted_temporary_symlinks: not cleaned: $(ls -A "$shared" | grep -c "^$prefix")"
    # A folder and another user's file with a temporary's name stay.
    as_nobody mkdir "$shared/${prefix}0000d1d0"
    "$softvdb" vdb sphere.yaml -q -o "$shared/v.vdb"
    [ -d "$shared/${prefix}0000d1d0" ] && pass || fail "cleanup_removes_a_folder"
else
    echo "SKIP part: the shared-folder attacks need root and the user nobody (runuser)"
fi

# Another user's 0777 file in the way passes on nothing: the output follows
# the umask (as root, which can make a file another user's).
if [ "$(id -u)" = 0 ]; then
    : >planted.exr && chown 65534 planted.exr && chmod 777 planted.exr
    (umask 077 && "$softvdb" render sphere.yaml --resolution 16x9 -q -o planted.exr)
    [ "$(stat -c '%a %u' planted.exr)" = "600 0" ] && pass || fail "planted_file_mode: $(stat -c '%a %u' planted.exr)"
fi
# A link another user made in a shared folder, on the way to the output,
# is not followed (fs.protected_symlinks' rule, whatever the setting);
# one's own link is.
if [ "$(id -u)" = 0 ]; then
    mkdir -p stk victim_dir && chmod 1777 stk && ln -sfn "$PWD/victim_dir" stk/renders && chown -h 65534 stk/renders
    err=$("$softvdb" render sphere.yaml --resolution 16x9 -q -o stk/renders/out.exr 2>&1)
    [ $? -eq 1 ] && grep -q "stk/renders is a link another user made in a folder others may write" <<<"$err" \
        && [ -z "$(ls -A victim_dir)" ] && pass || fail "foreign_link_on_the_way: $err"
    chown -h 0 stk/renders
    "$softvdb" render sphere.yaml --resolution 16x9 -q -o stk/renders/out.exr && [ -f victim_dir/out.exr ] \
        && pass || fail "own_link_on_the_way"
fi
# A re-rendered 0600 file stays 0600; new files follow the umask, VDBs too.
"$softvdb" render sphere.yaml --resolution 16x9 -q -o mode.exr && chmod 600 mode.exr
"$softvdb" render sphere.yaml --resolution 16x9 -q -o mode.exr
[ "$(stat -c %a mode.exr)" = 600 ] && pass || fail "replaced_file_keeps_mode: $(stat -c %a mode.exr)"
for out in m.vdb m.exr m.ply m.obj; do
    case $out in *.vdb) c=vdb ;; *.exr) c=render ;; *) c=mesh ;; esac
    (umask 027 && "$softvdb" $c sphere.yaml -q $( [ $c = render ] && echo --resolution 16x9 ) -o "$out")
    [ "$(stat -c %a "$out")" = 640 ] && pass || fail "new_file_follows_umask: $out is $(stat -c %a "$out")"
done
(umask 077 && "$softvdb" worm -q -o umask.yaml) && [ "$(stat -c %a umask.yaml)" = 600 ] && pass || fail "worm_follows_umask"

# A legal 250-character name: the temporary's name is short whatever it is.
long=$(printf 'n%.0s' $(seq 246)).exr
"$softvdb" render sphere.yaml --resolution 16x9 -q -o "$long" && [ -f "$long" ] && pass || fail "long_name_past_name_max"

# Signals that end a run: each removes the temporary (delivered by strace
# at the temporary's fsync) and exits 128 + the signal.
for sig in HUP QUIT USR1 USR2 XCPU TERM INT PIPE ALRM VTALRM PROF IO PWR 40; do
    rm -f sig.exr
    (strace -qq -f -o /dev/null -e trace=fsync -e inject=fsync:signal=$sig:when=1 "$softvdb" render sphere.yaml --resolution 16x9 -q -o sig.exr; echo $? >sig.code) 2>/dev/null
    code=$(cat sig.code)
    number=$sig
    case $sig in *[!0-9]*) number=$(kill -l $sig) ;; esac
    if [ "$code" -eq $(( 128 + number )) ] && [ -z "$(ls -A | grep '^\.softvdb-tmp-')" ] && [ ! -e sig.exr ]; then pass
    else fail "signal_$sig: exit $code, left: $(ls -A | grep -c '^\.softvdb-tmp-')"; ls -A | grep '^\.softvdb-tmp-' | xargs -r rm -f; fi
done

# SIGXFSZ is ignored (past ulimit -f, the write fails with EFBIG and says
# so): sent at the fsync, it leaves the run to finish. The run then exits
# under strace, where LeakSanitizer cannot work (it needs ptrace itself).
rm -f sig.exr
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" strace -qq -f -o /dev/null -e trace=fsync -e inject=fsync:signal=XFSZ:when=1 "$softvdb" render sphere.yaml --resolution 16x9 -q -o sig.exr 2>/dev/null \
    && [ -f sig.exr ] && [ -z "$(ls -A | grep '^\.softvdb-tmp-')" ] && pass || fail "signal_XFSZ ignored"

# A FIFO as the scene or the rig: refused at once instead of waiting for a writer.
mkfifo fifo.yaml
refused fifo_scene "fifo.yaml: is a pipe (FIFO), not a scene file" info fifo.yaml
refused fifo_rig "fifo.yaml: is a pipe (FIFO), not a rig file" worm fifo.yaml -o c.yaml

# Ids: another key's default name or the ground's gave one Cryptomatte hash
# to two objects; bytes that are not UTF-8 broke the manifest's JSON.
key ', id: ground' idg.yaml
refused id_ground "keys\[0\].id: 'ground' is the name outputs give the ground" info idg.yaml
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 4}\n  - {shape: sphere, center: [2, 0, 0], radius: 4, id: key_0}\n' >idk.yaml
refused id_default_name "keys\[1\].id: 'key_0' has the form key_<index>" info idk.yaml
key ", id: \"a$(printf '\377')b\"" idu.yaml
refused id_not_utf8 "keys\[0\].id: is not valid UTF-8" info idu.yaml
key ", id: $(printf 'é%.0s' $(seq 256))" ide.yaml
"$softvdb" info ide.yaml >/dev/null 2>&1 && pass || fail "id_counted_in_characters: 256 two-byte characters refused"

# Unbounded work: rays and lights.
printf 'render: {samples: 4096, ambient_occlusion: 256}\ncamera: {position: [0, 5, 30], look_at: [0, 0, 0], resolution: [640, 360]}\nlights:\n  - {position: [0, 10, 0], radius: 1, samples: 1024}\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 4}\n' >rays.yaml
refused rays_47_hours "traces up to 1.2089e+12 rays, more than the limit of 1e+11; lower --samples" render rays.yaml -o rays.exr
"$softvdb" info rays.yaml | grep -q '^rays        at most 1.21e+12 for a render (640x360, 4096 samples per pixel, 1280 rays a shading point)' && pass || fail "info_prints_rays"
refused max_rays_option "at 1 sample per pixel, .*more than the limit of 1000;" render sphere.yaml --resolution 64x36 --max-rays 1000 -o r.exr
{ printf 'lights:\n'; for i in $(seq 257); do printf '  - {direction: [0, -1, 0]}\n'; done; printf 'keys: []\n'; } >lights.yaml
refused lights_257 "lights: holds 257 lights, more than the 256" info lights.yaml

# --skip-existing took a 0-byte or truncated file for a finished frame.
for out in s.exr s.vdb s.obj s.ply; do
    case $out in *.vdb) c=(vdb) ;; *.exr) c=(render --resolution 64x36) ;; *) c=(mesh) ;; esac
    "$softvdb" "${c[@]}" sphere.yaml -q -o "$out"
    cp "$out" whole
    for cut in zero half short; do
        case $cut in zero) : >"$out" ;; half) head -c $(( $(stat -c %s whole) / 2 )) whole >"$out" ;; short) head -c $(( $(stat -c %s whole) - 1 )) whole >"$out" ;; esac
        said=$("$softvdb" "${c[@]}" sphere.yaml -o "$out" --skip-existing 2>/dev/null | head -1)
        [ "$said" = "redoing $out (incomplete)" ] && cmp -s "$out" whole && pass || fail "skip_existing_$cut: $out: $said"
    done
    said=$("$softvdb" "${c[@]}" sphere.yaml -o "$out" --skip-existing 2>/dev/null)
    [ "$said" = "skipped $out (exists)" ] && pass || fail "skip_existing_whole: $out: $said"
    # A byte changed in the middle keeps the file's form, not its checksum
    # (where the file system keeps extended attributes, as ext4 does).
    if /usr/bin/python3 -c "import os, sys; os.getxattr(sys.argv[1], 'user.softvdb.xxh3')" "$out" 2>/dev/null; then
        printf '\377' | dd of="$out" bs=1 seek=$(( $(stat -c %s "$out") / 2 )) conv=notrunc status=none
        said=$("$softvdb" "${c[@]}" sphere.yaml -o "$out" --skip-existing 2>/dev/null | head -1)
        [ "$said" = "redoing $out (incomplete)" ] && pass || fail "skip_existing_changed_byte: $out: $said"
    else
        echo "not checked here: $out has no extended attribute (a file system without them)"
    fi
    # A whole file of another user's is no frame of this user's (as root,
    # which can give a file away).
    if [ "$(id -u)" = 0 ]; then
        chown 65534 "$out"
        said=$("$softvdb" "${c[@]}" sphere.yaml -o "$out" --skip-existing 2>/dev/null | head -1)
        [ "$said" = "redoing $out (incomplete)" ] && [ "$(stat -c %u "$out")" = 0 ] && pass || fail "skip_existing_foreign: $out: $said"
    fi
done

# At a very small magic, mesh vertices fell back to grey where the render
# shows the key colours.
printf 'magic: 0.0001\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 4, color: [1, 0, 0]}\n  - {shape: sphere, center: [3, 0, 0], radius: 4, color: [0, 0, 1]}\n' >small_magic.yaml
"$softvdb" mesh small_magic.yaml -q -o small_magic.obj
grey=$(grep -c '^v .* 0.9063 0.9063 0.9063$' small_magic.obj)
[ "$grey" -eq 0 ] && pass || fail "small_magic_grey_vertices: $grey"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
