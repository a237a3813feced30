#!/usr/bin/env bash
# Runs each libFuzzer harness of a build of tests/fuzz for SECONDS (default
# 60), from a copy of its corpus; prints the executions of each. A crash
# leaves its input in FINDINGS (default build-fuzz/findings) and fails.
# The mutations follow FUZZ_SEED (default 1), so that a run CI fails is one
# anyone can repeat; set another seed, or 0 for a random one, to explore.
#   [FUZZ_SEED=N] tests/fuzz/run.sh BUILD_DIR [SECONDS] [FINDINGS]
set -u
build=$(realpath "$1")
seconds=${2:-60}
findings=${3:-$build/findings}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$findings"
status=0
for pair in scene_reader:scene key_reader:key rig:rig; do
    harness=${pair%%:*} corpus=${pair##*:}
    work=$(mktemp -d)
    # The small seeds: the big ones (a 275 KB alias bomb, 5000 brackets) stay
    # in the regression corpus but would slow every mutation down.
    find "$here/corpus/$corpus" -maxdepth 1 -type f -size -8k -exec cp {} "$work/" \;
    log=$build/$harness.log
    "$build/${harness}_fuzz" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=4096 -timeout=10 \
        -artifact_prefix="$findings/${harness}-" -print_final_stats=1 "$work" >"$log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
    echo "$harness: ${runs:-?} executions in ${seconds} s, exit $rc"
    [ "$rc" -eq 0 ] || { status=1; tail -30 "$log"; }
    rm -rf "$work"
done
exit $status
