#!/usr/bin/env bash
# The same bytes whichever code paths the CPU offers. glibc picks its pow,
# exp, sin and kin by the CPU at run time (FMA or not) and softvdb its
# vector width; the outputs must not depend on either. This runs every
# command on scenes of every shape and kernel (powers for n != 2, blinn's
# exp, the larva's sines) as the CPU comes, with glibc held to its paths
# for CPUs without AVX2 and FMA, and at each of softvdb's vector widths,
# and compares the outputs byte for byte.
# Usage: cpu_paths_test.sh SOFTVDB SCENES_DIR BENCH_SCENES_DIR
set -u
softvdb=$(realpath "$1")
scenes=$(realpath "$2")
bench=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {  # run OUT_DIR ENV...: every output of every case into OUT_DIR
    local out=$1; shift
    mkdir -p "$out"
    (
        set -e
        cd "$out"
        export "$@"
        "$softvdb" worm "$scenes/larva_seed.rig.yaml" -o crawl.yaml -q
        "$softvdb" mesh crawl.yaml --frame 13 --voxel-size 0.5 -o larva.ply -q
        "$softvdb" render crawl.yaml --frame 13 --resolution 96x54 -o larva.exr -q
        for s in "$bench/superellipsoids_30.yaml" "$bench/creases_stars.yaml" "$scenes/algebraic_pair.yaml"; do
            n=$(basename "$s" .yaml)
            "$softvdb" mesh "$s" -o "$n.obj" -q
            "$softvdb" vdb "$s" --grids field,surface,Cd -o "$n.vdb" -q
            for surface in exact guided mesh; do
                "$softvdb" render "$s" --resolution 96x54 --samples 2 --surface "$surface" -o "$n.$surface.exr" -q
            done
        done
    ) || { echo "FAIL: a command failed with $*"; exit 1; }
}

# glibc reads GLIBC_TUNABLES at start: without these it would take its
# AVX2 and FMA paths here.
run "$work/native" SOFTVDB_SIMD=auto
run "$work/no-fma" GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F SOFTVDB_SIMD=auto
run "$work/sse2" SOFTVDB_SIMD=sse2
run "$work/scalar" SOFTVDB_SIMD=scalar GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F

count=$(find "$work/native" -type f | wc -l)
[ "$count" -ge 18 ] || { echo "FAIL: only $count outputs"; exit 1; }
failed=0
for other in no-fma sse2 scalar; do
    if ! diff -r -q "$work/native" "$work/$other"; then
        echo "FAIL: outputs with $other differ from the CPU's own paths"
        failed=1
    fi
done
[ "$failed" -eq 0 ] && echo "cpu paths: $count outputs identical with glibc's paths without FMA and at every vector width"
exit "$failed"
