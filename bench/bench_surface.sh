#!/usr/bin/env bash
# Cost that follows the surface: `mesh` from the band around the surface
# against `mesh --full-field` (every key's whole box, the path before),
# and `vdb` with its grids, at voxel sizes 0.25, 0.125 and 0.0625, with wall
# time and peak resident memory of the whole process, best of RUNS. Where
# BASELINE names an older softvdb (one whose `vdb` built the level set from
# a mesh with meshToLevelSet), its `vdb` is timed too, in the same run.
#
#   bench/bench_surface.sh [BINARY] [SCENE]     VOXEL_SIZES="0.25 0.125 0.0625" RUNS=2 BASELINE=path
# Needs /usr/bin/time (Debian package `time`).
set -euo pipefail
softvdb=$(realpath "${1:-build/apps/softvdb}")
scene=$(realpath "${2:-scenes/large.yaml}")
sizes=${VOXEL_SIZES:-0.25 0.125 0.0625}
runs=${RUNS:-2}
baseline=${BASELINE:-}
work=$(mktemp -d /tmp/bench_surface.XXXXXX)
trap 'rm -rf "$work"' EXIT

# "seconds peakMiB" of the best of $runs runs (by time).
measure() {
    local best="" line
    for ((i = 0; i < runs; i++)); do
        /usr/bin/time -o "$work/time" -f "%e %M" "$@" >/dev/null 2>&1
        line=$(tail -1 "$work/time")
        if [[ -z "$best" ]] || awk -v a="${line% *}" -v b="${best% *}" 'BEGIN { exit !(a < b) }'; then best=$line; fi
    done
    awk -v l="$best" 'BEGIN { split(l, f, " "); printf "%.2f %.0f\n", f[1], f[2] / 1024 }'
}

echo "scene $scene; softvdb $("$softvdb" --version); $(nproc) cores; best of $runs"
[[ -n "$baseline" ]] && echo "baseline $baseline ($("$baseline" --version))"
printf '\n| h | mesh s | MiB | mesh --full-field s | MiB | full / band | vdb --grids surface s | MiB | vdb s (field + surface) | MiB |%s\n' \
    "${baseline:+ baseline vdb s | MiB | baseline / vdb |}"
printf '| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |%s\n' "${baseline:+ ---: | ---: | ---: |}"
for h in $sizes; do
    read -r ms mm < <(measure "$softvdb" mesh "$scene" --voxel-size "$h" -q -o "$work/m.ply")
    read -r fs fm < <(measure "$softvdb" mesh "$scene" --voxel-size "$h" --full-field -q -o "$work/f.ply")
    read -r ss sm < <(measure "$softvdb" vdb "$scene" --voxel-size "$h" --grids surface -q -o "$work/s.vdb")
    read -r vs vm < <(measure "$softvdb" vdb "$scene" --voxel-size "$h" -q -o "$work/v.vdb")
    extra=""
    if [[ -n "$baseline" ]]; then
        read -r bs bm < <(measure "$baseline" vdb "$scene" --voxel-size "$h" -q -o "$work/b.vdb")
        extra=" $bs | $bm | $(awk -v a="$bs" -v b="$vs" 'BEGIN { printf "%.1f×", a / b }') |"
    fi
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |%s\n' "$h" "$ms" "$mm" "$fs" "$fm" \
        "$(awk -v a="$fs" -v b="$ms" 'BEGIN { printf "%.1f×", a / b }')" "$ss" "$sm" "$vs" "$vm" "$extra"
done
