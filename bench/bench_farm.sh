#!/usr/bin/env bash
# Frames per minute of the 25-frame seed crawl: rendered locally in one
# process, and as a Slurm job array on a single-node cluster started here
# (tests/farm/slurm_cluster.sh; needs root, slurm-wlm and munge). The ratio
# is the engine's overhead on one machine.
#   bench/bench_farm.sh [BINARY]      RES=960x540 SAMPLES=4 by default
set -eu
softvdb=$(realpath "${1:-build/apps/softvdb}")
root=$(cd "$(dirname "$0")/.." && pwd)
res=${RES:-960x540}
samples=${SAMPLES:-4}
work=$(mktemp -d /tmp/softvdb-bench-farm.XXXXXX)
trap '"$root/tests/farm/slurm_cluster.sh" stop "$work/cluster" >/dev/null 2>&1; rm -rf "$work"' EXIT
cd "$work"
"$softvdb" worm -q -o crawl.yaml
"$root/tests/farm/slurm_cluster.sh" start "$work/cluster" >/dev/null || { echo "no Slurm here"; exit 1; }
source "$work/cluster/env"

seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }
fpm() { echo "scale=1; 25 * 60 / $1" | bc -l; }

printf '| run | wall s | frames per minute | local / run |\n| --- | ---: | ---: | ---: |\n'
mkdir a; local=$(seconds "$softvdb" render crawl.yaml --resolution "$res" --samples "$samples" -q -o a/c_####.exr)
printf '| local, one process, 2 threads | %.2f | %s | 1.00 |\n' "$local" "$(fpm "$local")"
for setting in "5 2" "1 1" "1 2"; do
    set -- $setting
    dir=farm_$1_$2; mkdir "$dir"
    t=$(seconds "$softvdb" farm render crawl.yaml -o "$dir/c_####.exr" --chunk "$1" --cpus-per-task "$2" --wait \
        -- --resolution "$res" --samples "$samples")
    for f in a/c_*.exr; do cmp -s "$f" "$dir/${f#a/}" || { echo "differs: $f"; exit 1; }; done
    printf '| Slurm array, chunks of %s, %s CPU a task | %.2f | %s | %.2f |\n' "$1" "$2" "$t" "$(fpm "$t")" \
        "$(echo "$local / $t" | bc -l)"
done
bytes=$(du -cb a/c_*.exr | tail -1 | cut -f1)
echo
echo "bytes written per frame: $((bytes / 25)) (EXR, $res, ZIP)"
