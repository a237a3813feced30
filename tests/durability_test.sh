#!/usr/bin/env bash
# Outputs that survive crashes: fsync before the rename (seen with strace),
# temporaries named by host and PID, a sequence killed with SIGKILL leaving
# no partial file under a final name, and --skip-existing finishing it
# byte-identical to an uninterrupted run with no temporaries left.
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
        strace -f -y -qq -e trace=fsync,fdatasync,rename,renameat,renameat2 -o "$work/$kind.trace" \
            "$softvdb" "$kind" "$scenes/superellipsoid.yaml" --voxel-size 1 "${extra[@]}" -o "$work/$out" -q
        # The line numbers of the three events, in order.
        sync_tmp=$(grep -n "fsync([0-9]*<$work/$out.tmp-" "$work/$kind.trace" | head -1 | cut -d: -f1)
        moved=$(grep -n "rename.*\"$work/$out.tmp-[^\"]*\", \"$work/$out\"" "$work/$kind.trace" | head -1 | cut -d: -f1)
        sync_dir=$(grep -n "fsync([0-9]*<$work>)" "$work/$kind.trace" | tail -1 | cut -d: -f1)
        check "$kind: fsync, rename, fsync folder (${sync_tmp:-none} < ${moved:-none} < ${sync_dir:-none})" \
            test -n "$sync_tmp" -a -n "$moved" -a -n "$sync_dir" -a "${sync_tmp:-0}" -lt "${moved:-0}" -a "${moved:-0}" -lt "${sync_dir:-0}"
    done
    check "temporary names carry the host" grep -q "$out.tmp-$(hostname | tr -c 'A-Za-z0-9._\n' '_')-[0-9]*-0" "$work/vdb.trace"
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

# A stale temporary of a frame still to do, as a crashed writer leaves it
# (this host, a PID that is gone); and one of another host, which stays.
host=$(hostname | tr -c 'A-Za-z0-9._\n' '_')
printf 'partial' >"run/c_0025.exr.tmp-$host-999999999-0"
printf 'partial' >"run/c_0025.exr.tmp-otherhost-1-0"

# The rerun skips what exists and finishes the rest.
out=$("$softvdb" render crawl.yaml "${opts[@]}" --threads 2 --skip-existing -o run/c_####.exr 2>/dev/null)
check "the rerun skips the written frames" test "$(grep -c '^skipped .* (exists)$' <<<"$out")" -eq "$written"
check "and writes the others" test "$(grep -c '^wrote ' <<<"$out")" -eq $((25 - written))
same=1
for f in ref/c_*.exr; do cmp -s "$f" "run/${f#ref/}" || { same=0; echo "differs: $f"; }; done
check "resumed sequence identical to the uninterrupted one" test "$same" -eq 1
check "no temporaries of this host left" bash -c "! ls run | grep -q 'tmp-$host-'"
check "another host's temporary is left alone" test -e "run/c_0025.exr.tmp-otherhost-1-0"

# One log line a frame when stderr is not a terminal: frame, seconds, output.
"$softvdb" mesh crawl.yaml --frames 1-2 --voxel-size 2 -o log_####.obj 2>log.txt >/dev/null
check "a log line per frame" test "$(grep -cE '^softvdb: frame [0-9]+: [0-9.]+ s: log_000[12]\.obj$' log.txt)" -eq 2

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
