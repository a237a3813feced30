#!/usr/bin/env bash
# softvdb farm against a real single-node Slurm (slurm_cluster.sh): a
# 25-frame crawl through a job array byte-identical to a local render, a
# cancelled task and a failed one redone alone on resubmission with the other
# files untouched, --dry-run, and the refusals before anything is submitted.
# Exits 77 (skipped) with the reason where Slurm cannot start here.
#   farm_test.sh SOFTVDB
set -u
softvdb=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d /tmp/softvdb-farm.XXXXXX)
cluster=$work/cluster
cleanup() { "$here/slurm_cluster.sh" stop "$cluster" >/dev/null 2>&1; rm -rf "$work"; }
trap cleanup EXIT
passed=0
failed=0
check() {  # check NAME COMMAND...
    local name=$1; shift
    if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $name"; fi
}
expect_error() {  # expect_error NAME PATTERN ARGS...: exit 1, one error line matching PATTERN
    local name=$1 pattern=$2; shift 2
    local err code
    err=$("$softvdb" "$@" 2>&1 >/dev/null)
    code=$?
    if [ "$code" -eq 1 ] && [ "$(wc -l <<<"$err")" -eq 1 ] && grep -q "^softvdb: error: .*$pattern" <<<"$err"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1)); echo "FAIL: $name (exit $code): $err"
    fi
}
cd "$work" || exit 1
"$softvdb" worm -q -o crawl.yaml
mkdir local farm bad
opts=(--resolution 240x135 --samples 4)

# Refusals that need no cluster: they come before anything is submitted.
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: -1}\n' >bad.yaml
expect_error "bad scene" "bad.yaml:2:.*radius: must be > 0" farm render bad.yaml -o bad/b.exr --dry-run
expect_error "missing frames" "has no frames in 90-99" farm render crawl.yaml -o bad/c_####.exr --frames 90-99 --dry-run
expect_error "no #### for many frames" "has no #### for the frame number" farm render crawl.yaml -o bad/c.exr --dry-run
expect_error "bad extension" "must be an .exr" farm render crawl.yaml -o bad/c_####.png --dry-run
expect_error "a forwarded typo" "not valid for 'render'" farm render crawl.yaml -o bad/c_####.exr --dry-run -- --sample 4
expect_error "a forwarded option farm sets" "--threads is set by farm" farm render crawl.yaml -o bad/c_####.exr --dry-run -- --threads 2
err=$(PATH=/nonexistent "$softvdb" farm render crawl.yaml -o bad/c_####.exr 2>&1 >/dev/null)
check "no sbatch: says so and points to --dry-run" grep -q '^softvdb: error: sbatch is not installed.*--dry-run' <<<"$err"
check "nothing written by refusals" test -z "$(ls bad)"

# --dry-run: the script, nothing submitted.
script=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --chunk 5 --max-running 2 --cpus-per-task 1 \
         --time-limit 10 --dry-run -- "${opts[@]}")
check "dry run: an array of 5 throttled to 2" grep -q '^#SBATCH --array=0-4%2$' <<<"$script"
check "dry run: time limit" grep -q '^#SBATCH --time=10$' <<<"$script"
check "dry run: chunks of 5" grep -q '^ranges=(1-5 6-10 11-15 16-20 21-25)$' <<<"$script"
check "dry run: absolute paths and options" grep -qF "'$softvdb' render '$work/crawl.yaml' --frames \"\$range\" -o '$work/farm/c_####.exr' --skip-existing --threads 1 '--resolution' '240x135' '--samples' '4'" <<<"$script"
check "dry run: nothing written" test -z "$(ls -A farm)"
check "dry run: the log path in the submission's folder, quoted whole" grep -qF "#SBATCH --output=\"$work/farm/softvdb-render-crawl-XXXXXXXX/%A_%a.log\"" <<<"$script"
expect_error "a log folder an #SBATCH line cannot carry" "cannot carry" farm render crawl.yaml -o bad/c_####.exr --log-dir "$(mkdir -p 'quote"d' && echo 'quote"d')" --dry-run

start=$("$here/slurm_cluster.sh" start "$cluster")
if [ $? -ne 0 ]; then
    echo "$passed passed, $failed failed before the cluster; ${start:-SKIP: the Slurm fixture did not start}"
    [ "$failed" -eq 0 ] || exit 1
    exit 77
fi
source "$cluster/env"

# identical PREFIX COUNT: COUNT local/PREFIX* files, each equal to its farm/ twin.
identical() {
    local f ok=0
    for f in local/"$1"*; do cmp -s "$f" "farm/${f#local/}" || { ok=1; echo "differs: $f"; }; done
    [ "$ok" -eq 0 ] && [ "$(ls farm/"$1"* | wc -l)" -eq "$2" ]
}

# The whole crawl locally, then on the farm: byte-identical.
"$softvdb" render crawl.yaml "${opts[@]}" -q -o local/c_####.exr
out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --chunk 5 --cpus-per-task 1 --wait -- "${opts[@]}" 2>farm.err)
check "farm --wait exits 0" test $? -eq 0
check "farm printed the job" grep -q '^submitted job [0-9]*: 5 array tasks for 25 missing frames of 25' <<<"$out"
check "25 farm frames byte-identical to the local render" identical c_ 25
check "one log per task" test "$(ls farm/softvdb-render-crawl-*/*_*.log | wc -l)" -eq 5
check "the script is kept" test -s farm/softvdb-render-crawl-*/job.sbatch
check "no temporaries" bash -c "! ls -A farm farm/*/ | grep -q 'softvdb-tmp-\|\.status\.'"

# Nothing missing: nothing submitted.
out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --chunk 5 --wait -- "${opts[@]}")
check "complete: nothing to do" grep -q '^nothing to do: all 25 outputs' <<<"$out"

mtimes() { stat -c '%n %Y.%y' farm/c_*.exr; }
# resubmit WHEN "N array task(s)" "N missing frame(s)": rerun with --wait; only the missing frames are
# written, the others keep their times, and the set is whole again.
resubmit() {
    local when=$1 tasks=$2 missing=$3 before out unchanged n=${3%% *}
    before=$(mtimes)
    out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --chunk 5 --wait -- "${opts[@]}" 2>/dev/null)
    check "$when: $tasks for $missing" grep -q "^submitted job [0-9]*: $tasks for $missing of 25" <<<"$out"
    unchanged=$(comm -12 <(sort <<<"$before") <(mtimes | sort) | wc -l)
    check "$when: the $((25 - n)) other files untouched" test "$unchanged" -eq $((25 - n))
    check "$when: complete and identical" identical c_ 25
}
# A task that fails: frame 12's output is a folder. --wait names the chunk and its log.
rm farm/c_00{11..15}.exr
mkdir farm/c_0012.exr
before=$(mtimes)
err=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --chunk 5 --wait -- "${opts[@]}" 2>&1 >/dev/null)
code=$?
check "a failed chunk exits 1" test "$code" -eq 1
check "and is named with its log" grep -q "^softvdb: error: job [0-9]*: 1 of 1 chunk failed: frames 11-15 (exit code 1, log $work/farm/softvdb-render-crawl-[0-9a-f]\{8\}/[0-9]*_0.log)" <<<"$err"
check "the log says why" grep -q "c_0012.exr: it is a folder" farm/softvdb-render-crawl-*/*_0.log
rmdir farm/c_0012.exr
# Resubmitted: only the chunk with missing frames runs, and in it only the missing frames.
resubmit "after the failure" "1 array task" "4 missing frames"

# A cancelled task: one at a time, the last one cancelled while pending.
rm farm/c_00{01..10}.exr farm/c_0025.exr
out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --chunk 5 --max-running 1 -- "${opts[@]}")
job=$(sed -n 's/^submitted job \([0-9]*\):.*/\1/p' <<<"$out")
check "submitted without waiting" test -n "$job"
scancel "${job}_2"
for _ in $(seq 1 120); do [ -z "$(squeue -h -r -j "$job" -o %i 2>/dev/null)" ] && break; sleep 1; done
check "cancelled chunk's frames missing" test ! -e farm/c_0025.exr
resubmit "after the cancel" "1 array task" "1 missing frame"

# Meshes and grids too, in chunks of 7 and 2 CPUs a task.
"$softvdb" vdb "$work/crawl.yaml" --frames 1-4 --voxel-size 2 -q -o "$work/local/v_####.vdb"
"$softvdb" farm vdb crawl.yaml --frames 1-4 -o farm/v_####.vdb --chunk 3 --cpus-per-task 2 --wait -- --voxel-size 2 >/dev/null 2>&1
check "VDB frames from the farm identical to local ones (same absolute paths)" identical v_ 4

# A folder whose name holds a space, a '%', a '#' and a "'": unquoted, sbatch
# splits an #SBATCH line at the space, ends it at the '#', pairs the "'", and
# expands '%' in log names.
odd="farm/with space 100% #2 o'neil"
mkdir "$odd"
"$softvdb" farm mesh crawl.yaml --frames 1-2 -o "$odd/m_####.ply" --chunk 1 --wait -- --voxel-size 2 >/dev/null 2>&1
check "a folder with a space and a %: every mesh" test -s "$odd/m_0001.ply" -a -s "$odd/m_0002.ply"
check "and a log per task inside it" test "$(ls "$odd"/softvdb-mesh-crawl-*/*_*.log 2>/dev/null | wc -l)" -eq 2

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
