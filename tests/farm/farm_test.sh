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
# What the tasks' logs would each say, said at submission: a default voxel
# size too coarse for the keys.
printf 'keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 0.1}\n' >small.yaml
err=$("$softvdb" farm mesh small.yaml -o farm/s_####.ply --dry-run 2>&1 >/dev/null)
check "dry run: the scene's warnings, at submission" grep -q '^softvdb: warning: small.yaml sets no voxel_size' <<<"$err"
err=$("$softvdb" farm mesh small.yaml -o farm/s_####.ply --dry-run -- --voxel-size 0.01 2>&1 >/dev/null)
check "dry run: no warning once a voxel size is chosen" test -z "$err"
expect_error "a log folder an #SBATCH line cannot carry" "cannot carry" farm render crawl.yaml -o bad/c_####.exr --log-dir "$(mkdir -p 'quote"d' && echo 'quote"d')" --dry-run


# Values that would become code or options in the script: refused, and no
# command of theirs runs.
nl_scene=$'x\ntouch PWNED_SCENE\n.yaml'
cp crawl.yaml "$nl_scene"
expect_error "a line break in the scene path" "the scene path .* holds a control character" farm render "$nl_scene" -o bad/c_####.exr --dry-run
expect_error "a line break in --partition" "--partition 'main\\\\ntouch PWNED' is not a Slurm partition name" farm render crawl.yaml -o bad/c_####.exr --partition $'main\ntouch PWNED' --dry-run
expect_error "an option in --partition" "is not a Slurm partition name" farm render crawl.yaml -o bad/c_####.exr --partition 'main --comment=x' --dry-run
expect_error "an option in --time-limit" "--time-limit '5 --comment=x' is not in one of Slurm's forms" farm render crawl.yaml -o bad/c_####.exr --time-limit '5 --comment=x' --dry-run
# The same through a name the command line does not show: the current
# folder, or a link on the way to the scene.
nl_dir=$'nl\ntouch PWNED_DIR\n#'
mkdir -p "$nl_dir" && cp crawl.yaml "$nl_dir/s.yaml" && ln -sfn "$nl_dir" nl_link
err=$(cd "$nl_dir" && "$softvdb" farm render s.yaml -o c_####.exr --dry-run 2>&1)
check "a line break in the current folder" grep -q "the output, resolved, .* holds a control character" <<<"$err"
err=$("$softvdb" farm render nl_link/s.yaml -o bad/c_####.exr --dry-run 2>&1)
check "a line break behind a link" grep -q "the scene path, resolved, .* holds a control character" <<<"$err"
check "no injected command ran" test ! -e PWNED_SCENE -a ! -e PWNED -a ! -e PWNED_DIR -a ! -e "$nl_dir/PWNED_DIR"
# A log folder other users may rename things in (writable by them, no
# sticky bit) is refused: Slurm opens the logs by name, through any link
# swapped in. With the sticky bit, as /tmp has it, it is taken.
mkdir -p open_logs && chmod 777 open_logs
expect_error "a log folder others may swap entries in" "open_logs is writable by other users and has no sticky bit" farm render crawl.yaml -o open_logs/c_####.exr --dry-run
check "and --log-dir elsewhere is the way out" bash -c "'$softvdb' farm render crawl.yaml -o open_logs/c_####.exr --log-dir farm --dry-run >/dev/null"
chmod 1777 open_logs
check "a sticky open_logs folder is taken" bash -c "'$softvdb' farm render crawl.yaml -o open_logs/c_####.exr --dry-run >/dev/null"
for limit in 30 1:30 1:00:00 2-12 2-12:30 2-12:30:15 UNLIMITED; do
    check "time limit $limit accepted" bash -c "'$softvdb' farm render crawl.yaml -o farm/c_####.exr --time-limit '$limit' --dry-run | grep -qx '#SBATCH --time=$limit'"
done
# What would fail on every node is refused before submitting.
expect_error "a missing executable" "--executable .*/nowhere/softvdb is not an executable file" farm render crawl.yaml -o bad/c_####.exr --executable /nowhere/softvdb --dry-run
expect_error "a missing output folder" "the output folder .*/no_such_folder does not exist" farm render crawl.yaml -o no_such_folder/c_####.exr --dry-run
printf 'frames:\n  list:\n    - {frame: 1, camera: {position: [0, 0, 10], look_at: [0, 0, 0]}, keys: [{shape: sphere, center: [0, 0, 0], radius: 2}]}\n    - {frame: 2, camera: {position: [0, 0, -10], look_at: [0, 0, 0]}, keys: [{shape: sphere, center: [0, 0, 0], radius: 2}]}\n' >degenerate.yaml
expect_error "a degenerate camera at a shutter time" "camera: look_at must differ from position" farm render degenerate.yaml -o bad/d_####.exr --frames 1 --dry-run -- --shutter 0,1 --samples 1
printf 'frames:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 2, id: a}]}\n    - {frame: 2, keys: [{shape: sphere, center: [1, 0, 0], radius: 2, id: b}]}\n' >lost.yaml
expect_error "a key lost between frames (motion pass)" "frame 1's key 'a' is not in frame 2" farm render lost.yaml -o bad/l_####.exr --dry-run -- --passes motion
expect_error "a key lost between frames (v grid)" "frame 1's key 'a' is not in frame 2" farm vdb lost.yaml -o bad/l_####.vdb --dry-run -- --grids surface,v
# Paths as the kernel resolves them: lnk/.. is the link target's parent.
mkdir -p real/sub && ln -s real/sub lnk
script=$("$softvdb" farm render crawl.yaml -o lnk/../c_####.exr --dry-run)
check "paths resolved as the kernel does" grep -qF " -o '$work/real/c_####.exr' " <<<"$script"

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

# same_frames A B: farm/c_A … c_B exist, each equal to its local twin.
same_frames() {
    local f ok=0
    for f in $(seq -f 'c_%04g.exr' "$1" "$2"); do cmp -s "local/$f" "farm/$f" || { ok=1; echo "differs: $f"; }; done
    [ "$ok" -eq 0 ]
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

# --- a shared log folder, its other users, and Slurm itself -----------------
as_nobody() { runuser -u nobody -- "$@"; }
chmod 755 "$work"
shared=$work/shared
mkdir "$shared" && chmod 1777 "$shared"
printf 'root only\n' >victim && chmod 600 victim
if as_nobody true 2>/dev/null; then
    # Status names of the old layout planted as symlinks to a file of root's
    # for the next job ids, and a status saying 0 for a task to be cancelled.
    next=$(( $(sbatch --parsable --wrap true) + 1 ))
    for id in $(seq "$next" $(( next + 5 ))); do
        for t in 0 1 2; do as_nobody ln -s "$work/victim" "$shared/softvdb-mesh-crawl-${id}_$t.status"; done
        printf '0\n' | as_nobody tee "$shared/softvdb-mesh-crawl-${id}_2.status.planted" >/dev/null
    done
    ( "$softvdb" farm mesh crawl.yaml --frames 1-3 -o "$shared/m_####.ply" --max-running 1 --wait -- --voxel-size 2 >wait.out 2>wait.err; echo $? >wait.code ) &
    waiter=$!
    for _ in $(seq 1 60); do job=$(sed -n 's/^submitted job \([0-9]*\):.*/\1/p' wait.out 2>/dev/null); [ -n "$job" ] && break; sleep 0.5; done
    folder=$(sed -n 's/.*script and logs in \(.*\)$/\1/p' wait.out)
    scancel "${job}_2"
    wait "$waiter"
    check "planted statuses: a cancelled task still fails --wait" test "$(cat wait.code)" -eq 1
    check "planted status symlinks: the file they point to is untouched" test "$(cat victim)" = "root only"
    check "the submission folder is this user's alone" bash -c "! runuser -u nobody -- touch '$folder/x' 2>/dev/null"
    check "the script Slurm ran is the one kept" bash -c "scontrol write batch_script $job - | cmp -s - '$folder/job.sbatch'"
    check "the cancelled frame is missing" test ! -e "$shared/m_0003.ply"
else
    echo "SKIP part: the shared-folder attacks need the user nobody (runuser)"
fi

# A cancelled task is a failure of --wait, with Slurm's word for it.
rm -f farm/c_002*.exr
# The files of the waiter before this one go first: read before the new
# waiter truncates them, their job id would be the last section's.
rm -f wait.out wait.err wait.code
( "$softvdb" farm render crawl.yaml -o farm/c_####.exr --frames 20-25 --max-running 1 --wait -- "${opts[@]}" >wait.out 2>wait.err; echo $? >wait.code ) &
waiter=$!
for _ in $(seq 1 60); do job=$(sed -n 's/^submitted job \([0-9]*\):.*/\1/p' wait.out 2>/dev/null); [ -n "$job" ] && break; sleep 0.5; done
scancel "${job}_5"
wait "$waiter"
check "a cancelled task: --wait exits 1" test "$(cat wait.code)" -eq 1
check "and names it" grep -q "frames 25-25 (no status" wait.err

# One failed squeue is not the end: the controller stopped for 25 s (its
# replies time out after 20) while --wait polls.
rm -f farm/c_001*.exr
ctld=$(awk '$1 == "slurmctld" {print $2}' "$cluster/pids")
rm -f wait.out wait.err wait.code
( "$softvdb" farm render crawl.yaml -o farm/c_####.exr --frames 10-15 --max-running 1 --wait -- "${opts[@]}" >wait.out 2>wait.err; echo $? >wait.code ) &
waiter=$!
sleep 3
kill -STOP "$ctld"; sleep 25; kill -CONT "$ctld"
wait "$waiter"
check "squeue failed meanwhile" grep -q "squeue failed.*asking again" wait.err
check "--wait still ends well" test "$(cat wait.code)" -eq 0
check "with every frame" same_frames 10 15

# Resubmitting while the first array runs leaves its frames to it.
rm -f farm/c_00*.exr
out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --frames 1-6 --chunk 2 --max-running 1 -- "${opts[@]}")
first=$(sed -n 's/^submitted job \([0-9]*\):.*/\1/p' <<<"$out")
out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --frames 1-9 --chunk 2 --wait -- "${opts[@]}" 2>/dev/null)
# The first array's tasks still pending or running: all three (frames 1-6),
# or on a loaded machine the last two or one, if its first task finished
# while the second command read the scene.
busy="^frames [135]-6 of farm/c_####.exr are being rendered by job $first "
check "resubmission: says who renders what" grep -Eq "$busy" <<<"$out"
grep -Eq "$busy" <<<"$out" || printf 'the second farm command printed:\n%s\n' "$out"
check "resubmission: submits only the rest" grep -q "^submitted job [0-9]*: 2 array tasks for 3 missing frames of 9" <<<"$out"
for _ in $(seq 1 120); do [ -z "$(squeue -h -r -j "$first" -o %i 2>/dev/null)" ] && break; sleep 1; done
check "resubmission: everything whole and identical" same_frames 1 9

# A truncated output is not a finished frame: resubmitted, and redone.
head -c 1000 local/c_0004.exr >farm/c_0004.exr
out=$("$softvdb" farm render crawl.yaml -o farm/c_####.exr --frames 1-9 --wait -- "${opts[@]}" 2>/dev/null)
check "a truncated frame is resubmitted" grep -q "^submitted job [0-9]*: 1 array task for 1 missing frame of 9" <<<"$out"
check "and redone whole" cmp -s farm/c_0004.exr local/c_0004.exr
check "its log says so" grep -q "redoing .*c_0004.exr (incomplete)" $(ls -t farm/softvdb-render-crawl-*/*.log | head -1)

# A task Slurm can never run (more CPUs than any node): --wait gives up with the reason.
err=$(timeout 120 "$softvdb" farm mesh crawl.yaml --frames 1 -o farm/never_####.ply --cpus-per-task 4096 --wait -- --voxel-size 2 2>&1 >/dev/null)
check "never schedulable: the reason" grep -q "^softvdb: error: job [0-9]*: Slurm will never run task 0: PartitionConfig: .*; the job was cancelled" <<<"$err"
check "never schedulable: nothing left in the queue" test -z "$(squeue -h -u root -n softvdb-mesh-crawl -o %i)"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
