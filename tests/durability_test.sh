#!/usr/bin/env bash
# Outputs that survive crashes: an exclusive temporary, fsync before the
# rename (seen with strace), a sequence killed with SIGKILL leaving no
# partial file under a final name, and --skip-existing finishing it
# byte-identical to an uninterrupted run: the dead writer's temporary
# removed, a live (locked) one and anything not a temporary left alone.
#   durability_test.sh SOFTVDB SCENES_DIR
set -u
softvdb=$(realpath "$1")
scenes=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
check() {  # check NAME COMMAND...
    local name=$1; shift
    if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $name"; fi
}
cd "$work" || exit 1

# fsync of the temporary file, then the rename, then fsync of the folder.
if command -v strace >/dev/null; then
    for kind in mesh render vdb; do
        extra=()
        case $kind in mesh) out=d.obj ;; render) out=d.exr; extra=(--resolution 32x18) ;; vdb) out=d.vdb ;; esac
        strace -f -y -qq -e trace=openat,fsync,fdatasync,rename,renameat,renameat2 -o "$work/$kind.trace" \
            "$softvdb" "$kind" "$scenes/superellipsoid.yaml" --voxel-size 1 "${extra[@]}" -o "$work/$out" -q
        # The line numbers of the four events, in order.
        created=$(grep -n 'openat([0-9]*<'"$work"'>, "\.softvdb-tmp-[0-9a-f]\{16\}-[0-9a-f]\{8\}", O_RDWR|O_CREAT|O_EXCL|O_NOFOLLOW|O_CLOEXEC, 0666)' "$work/$kind.trace" | head -1 | cut -d: -f1)
        sync_tmp=$(grep -n "fsync([0-9]*<$work/\.softvdb-tmp-" "$work/$kind.trace" | head -1 | cut -d: -f1)
        moved=$(grep -n "renameat.*\"\.softvdb-tmp-[^\"]*\", [0-9]*<$work>, \"$out\"" "$work/$kind.trace" | head -1 | cut -d: -f1)
        sync_dir=$(grep -n "fsync([0-9]*<$work>)" "$work/$kind.trace" | tail -1 | cut -d: -f1)
        check "$kind: exclusive create, fsync, rename, fsync folder (${created:-none} < ${sync_tmp:-none} < ${moved:-none} < ${sync_dir:-none})" \
            test -n "$created" -a -n "$sync_tmp" -a -n "$moved" -a -n "$sync_dir" -a "${created:-0}" -lt "${sync_tmp:-0}" -a "${sync_tmp:-0}" -lt "${moved:-0}" -a "${moved:-0}" -lt "${sync_dir:-0}"
        check "$kind: nothing opened by the output's own name" bash -c "! grep -q 'open.*\"[^\"]*$out\"' '$work/$kind.trace'"
    done
else
    echo "SKIP part: strace is not installed (apt-get install strace)"
fi

# A reference sequence, uninterrupted.
"$softvdb" worm -q -o crawl.yaml
mkdir ref run
opts=(--resolution 320x180 --samples 4)
"$softvdb" render crawl.yaml "${opts[@]}" -q --threads 1 -o ref/c_####.exr

# The same, killed with SIGKILL part-way: no handler runs, temporaries stay.
"$softvdb" render crawl.yaml "${opts[@]}" -q --threads 1 -o run/c_####.exr &
pid=$!
for _ in $(seq 1 400); do
    [ "$(ls run | grep -c '^c_[0-9]*\.exr$')" -ge 6 ] && break
    sleep 0.05
done
kill -9 "$pid"
wait "$pid" 2>/dev/null
written=$(ls run | grep -c '^c_[0-9]*\.exr$')
check "killed part-way ($written of 25 frames written)" test "$written" -ge 1 -a "$written" -lt 25
whole=1
for f in run/c_*.exr; do cmp -s "$f" "ref/${f#run/}" || { whole=0; echo "partial or different: $f"; }; done
check "every file under a final name is whole" test "$whole" -eq 1

# A writer killed between writing its temporary and renaming it: strace
# sends SIGKILL at its first fsync, so no handler runs and the temporary of
# frame 25 stays. Its name gives that frame's prefix. Beside it: a live
# temporary (another writer holds its lock), a folder and a longer name of
# the same prefix, and a symlink of it, planted, pointing outside.
(strace -qq -f -o /dev/null -e trace=fsync -e inject=fsync:signal=KILL \
    "$softvdb" render crawl.yaml "${opts[@]}" -q --frames 25 -o run/c_####.exr; true) 2>/dev/null
stale=$(ls -A run | grep '^\.softvdb-tmp-[0-9a-f]\{16\}-[0-9a-f]\{8\}$')
check "the killed writer left one temporary" test -n "$stale" -a "$(wc -l <<<"$stale")" -eq 1
prefix=${stale%????????}
printf 'keep' >outside
ln -s "$work/outside" "run/${prefix}0000cccc"
# -o: the lock stays with flock, and its sleep keeps no descriptor of ours.
flock -o "run/${prefix}0000aaaa" sleep 300 </dev/null >/dev/null 2>&1 &
holder=$!
for _ in $(seq 1 100); do [ -e "run/${prefix}0000aaaa" ] && break; sleep 0.05; done
# And one whose writer runs in another PID namespace (a container on this
# host name): its PID means nothing here, its lock does.
nsholder=
if unshare --pid --fork true 2>/dev/null; then
    unshare --pid --fork flock -o "run/${prefix}0000eeee" sleep 300 </dev/null >/dev/null 2>&1 &
    nsholder=$!
    for _ in $(seq 1 100); do [ -e "run/${prefix}0000eeee" ] && break; sleep 0.05; done
fi
mkdir "run/${prefix}0000bbbb"
printf 'mine' >"run/${prefix}00000001.bak"

# The rerun skips what exists and finishes the rest.
out=$("$softvdb" render crawl.yaml "${opts[@]}" --threads 2 --skip-existing -o run/c_####.exr 2>/dev/null)
check "the rerun skips the written frames" test "$(grep -c '^skipped .* (exists)$' <<<"$out")" -eq "$written"
check "and writes the others" test "$(grep -c '^wrote ' <<<"$out")" -eq $((25 - written))
same=1
for f in ref/c_*.exr; do cmp -s "$f" "run/${f#ref/}" || { same=0; echo "differs: $f"; }; done
check "resumed sequence identical to the uninterrupted one" test "$same" -eq 1
check "the dead writer's temporary is removed" test ! -e "run/$stale"
check "a live temporary is left alone" test -e "run/${prefix}0000aaaa"
check "so are a folder and a name that only starts like one" test -d "run/${prefix}0000bbbb" -a -e "run/${prefix}00000001.bak"
check "a planted symlink is removed, not followed" test ! -L "run/${prefix}0000cccc" -a "$(cat outside)" = keep
if [ -n "$nsholder" ]; then
    check "so is one of another PID namespace" test -e "run/${prefix}0000eeee"
    # SIGKILL: the namespace's init (flock) ignores any other signal from outside.
    pkill -KILL -f "flock -o run/${prefix}0000eeee"; wait "$nsholder" 2>/dev/null
else
    echo "SKIP part: unshare --pid does not work here"
fi
pkill -P "$holder" sleep; kill "$holder" 2>/dev/null; wait "$holder" 2>/dev/null

# One log line a frame when stderr is not a terminal: frame, seconds, output.
"$softvdb" mesh crawl.yaml --frames 1-2 --voxel-size 2 -o log_####.obj 2>log.txt >/dev/null
check "a log line per frame" test "$(grep -cE '^softvdb: frame [0-9]+: [0-9.]+ s: log_000[12]\.obj$' log.txt)" -eq 2

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
