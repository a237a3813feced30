#!/usr/bin/env bash
# softvdb against splashsurf (pysplashsurf 0.14.1 from PyPI) on particle
# frames: the same surface (volume, area, vertices within half a cell) on
# the two SPlisHSPlasH frames, then the time and peak memory of meshing a
# frame tiled to about 1 M (and 10 M) particles, whole processes reading the
# same file on 2 threads, the two commands in turn, each writing a binary
# PLY (splashsurf's OBJ is text and takes it about 4 s longer at 1 M).
#   bench/bench_particles.sh SOFTVDB [WORK_DIR]
# Needs python3 -m venv and PyPI for pysplashsurf and scipy (in WORK_DIR/venv).
set -euo pipefail
softvdb=$(realpath "$1")
work=${2:-$(mktemp -d)}
here=$(cd "$(dirname "$0")" && pwd)
data=$here/../tests/data/particles
mkdir -p "$work"
work=$(realpath "$work")
cd "$work"
py=/usr/bin/python3
[ -x venv/bin/pysplashsurf ] || { "$py" -m venv venv && venv/bin/pip install -q pysplashsurf==0.14.1 scipy; }
r=0.025 c=0.5 t=0.6
h=$(awk -v r=$r -v c=$c 'BEGIN { print r * c }')
# As scripts, not shell functions: /usr/bin/time runs programs. The paths
# and settings reach them as environment variables, never as their text, so
# no path can become code; the scripts are made afresh, not written through
# whatever a shared folder holds under their names.
export BENCH_SPLASHSURF="$work/venv/bin/pysplashsurf" BENCH_SOFTVDB="$softvdb" BENCH_R="$r" BENCH_C="$c" \
    BENCH_T="$t" BENCH_H="$h"
rm -f splash ours
set -C # created exclusively (O_EXCL): a name planted since the rm fails the run
printf '%s\n' '#!/bin/sh' \
    'exec "$BENCH_SPLASHSURF" reconstruct "$1" -r="$BENCH_R" -l=2.0 -c="$BENCH_C" -t="$BENCH_T" -n 2 -q -o "$2"' >splash
printf '%s\n' '#!/bin/sh' \
    'exec "$BENCH_SOFTVDB" mesh "$1" --particle-radius "$BENCH_R" --voxel-size "$BENCH_H" --magic "$BENCH_T" --threads 2 -q -o "$2"' >ours
set +C
chmod +x splash ours

# peak_and_time CMD...: the median wall time and the largest peak RSS of 3 runs.
peak_and_time() {
    local times=() peaks=() i
    for i in 1 2 3; do
        /usr/bin/time -f '%e %M' -o t.txt "$@" >/dev/null 2>&1 || { echo "FAIL: $*" >&2; tail -1 t.txt >&2; exit 1; }
        read -r secs kib <t.txt
        times+=("$secs"); peaks+=("$kib")
    done
    printf '%s\n' "${times[@]}" | sort -n | sed -n 2p | tr '\n' ' '
    printf '%s\n' "${peaks[@]}" | sort -n | tail -1 | awk '{printf "%.0f MiB\n", $1 / 1024}'
}

# paired CMD_A... -- CMD_B...: three runs of each, taken in turn (A B A B A
# B) so that a drift in the machine's speed hits both alike; sets first and
# second to each's median time and peak, ratio to the median of A/B per pair.
paired() {
    local a=() b=() ta=() tb=() pa=() pb=() rs=() i
    while [ "$1" != -- ]; do a+=("$1"); shift; done
    shift
    b=("$@")
    for i in 1 2 3; do
        /usr/bin/time -f '%e %M' -o t.txt "${a[@]}" >/dev/null 2>&1 || { echo "FAIL: ${a[*]}" >&2; exit 1; }
        read -r secs kib <t.txt; ta+=("$secs"); pa+=("$kib")
        /usr/bin/time -f '%e %M' -o t.txt "${b[@]}" >/dev/null 2>&1 || { echo "FAIL: ${b[*]}" >&2; exit 1; }
        read -r secs kib <t.txt; tb+=("$secs"); pb+=("$kib")
        rs+=("$(awk -v x="${ta[-1]}" -v y="$secs" 'BEGIN { printf "%.3f", x / y }')")
    done
    first="$(printf '%s\n' "${ta[@]}" | sort -n | sed -n 2p) $(printf '%s\n' "${pa[@]}" | sort -n | tail -1 | awk '{printf "%.0f MiB", $1 / 1024}')"
    second="$(printf '%s\n' "${tb[@]}" | sort -n | sed -n 2p) $(printf '%s\n' "${pb[@]}" | sort -n | tail -1 | awk '{printf "%.0f MiB", $1 / 1024}')"
    ratio=$(printf '%s\n' "${rs[@]}" | sort -n | sed -n 2p)
}

echo "## The same surface (r = $r, support 4r, cell $h, threshold $t)"
for f in "$data"/*.vtk; do
    name=$(basename "$f" .vtk)
    ./splash "$f" "$name.splashsurf.ply"
    ./ours "$f" "$name.softvdb.ply"
    echo "$name: $(venv/bin/python "$here/compare_meshes.py" "$name.softvdb.ply" "$name.splashsurf.ply" --within "$(awk -v h=$h 'BEGIN { print h / 2 }')")"
done

for count in 1000000 ${BENCH_PARTICLES_LARGE:-}; do
    venv/bin/python "$here/tile_particles.py" "$data/double_dam_break_frame_01_4732_particles.vtk" tile.vtk --count "$count" >/dev/null
    echo
    echo "## $count particles (the first frame tiled), median of 3 runs in turn, peak RSS"
    paired ./splash tile.vtk tile.splashsurf.ply -- ./ours tile.vtk tile.softvdb.ply
    echo "splashsurf  $first"
    echo "softvdb     $second"
    echo "splashsurf / softvdb time: ${ratio}x (median of the three pairs' ratios)"
    [ "$count" = 1000000 ] && m=$second
done

# The rest on the 1 M particle frame: anisotropic kernels, and rendering at
# 1280x720 (the default, auto, which takes the exact march for this frame,
# and the mesh route) against meshing.
venv/bin/python "$here/tile_particles.py" "$data/double_dam_break_frame_01_4732_particles.vtk" tile.vtk --count 1000000 >/dev/null
common=(tile.vtk --particle-radius "$r" --voxel-size "$h" --magic "$t" --threads 2 -q)
echo
echo "## 1000000 particles: anisotropic kernels, rendering at 1280x720 (median of 3 runs, peak RSS)"
a=$(peak_and_time "$softvdb" mesh "${common[@]}" --anisotropic -o tile.anisotropic.ply)
d=$(peak_and_time "$softvdb" render "${common[@]}" --resolution 1280x720 -o tile.direct.exr)
g=$(peak_and_time "$softvdb" render "${common[@]}" --resolution 1280x720 --surface mesh -o tile.mesh.exr)
echo "mesh (above)              $m"
echo "mesh --anisotropic        $a"
echo "render (default: auto)    $d"
echo "render --surface mesh     $g"
awk -v m="${m%% *}" -v a="${a%% *}" -v d="${d%% *}" -v g="${g%% *}" 'BEGIN {
    printf "anisotropic / isotropic mesh: %.2fx\n", a / m
    printf "direct render / mesh render: %.2fx, direct render / mesh: %.2fx\n", d / g, d / m }'
