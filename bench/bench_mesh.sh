#!/usr/bin/env bash
# Times `softvdb mesh` on a scene at voxel sizes 0.25 and 0.125 and prints
# key-voxel evaluations per second; where Blender is on PATH (or $BLENDER
# names it), also times Blender's own metaball tessellation of an equivalent
# metaball (bench/blender_metaballs.py, run headless) at the same resolution
# and prints the ratio. Ends with a markdown table for docs/performance.md.
#
# Usage: bench/bench_mesh.sh [SOFTVDB_BINARY] [SCENE]
#   defaults: build/apps/softvdb scenes/large.yaml
#   environment: VOXEL_SIZES="0.25 0.125", RUNS=3, BLENDER=blender
#
# softvdb's figure is the wall clock of the whole process (start-up, scene
# reading, rasterisation, meshing, writing a binary .ply; best of $RUNS).
# Blender's is measured inside Blender around the depsgraph re-evaluation and
# to_mesh() only (best of 3, or 1 if a run takes over 60 s); no file I/O.
# Blender is a benchmark-only dependency.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
softvdb="${1:-build/apps/softvdb}"
scene="${2:-scenes/large.yaml}"
voxel_sizes="${VOXEL_SIZES:-0.25 0.125}"
runs="${RUNS:-3}"
blender="${BLENDER:-blender}"

[[ -x "$softvdb" ]] || { echo "bench_mesh: no softvdb binary at $softvdb (build first)" >&2; exit 1; }
[[ -r "$scene" ]] || { echo "bench_mesh: cannot read scene $scene" >&2; exit 1; }
have_blender=0
command -v "$blender" > /dev/null 2>&1 && have_blender=1

tmp="$(mktemp -d "${TMPDIR:-/tmp}/bench_mesh.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

now() { date +%s.%N; }
# Axis-aligned bounds of the vertices of a binary little-endian .ply with float x y z first.
ply_bbox() {
    command -v python3 > /dev/null 2>&1 || { echo "n/a (no python3)"; return 0; }
    python3 - "$1" <<'EOF'
import struct, sys
with open(sys.argv[1], "rb") as f:
    data = f.read()
end = data.index(b"end_header\n") + len(b"end_header\n")
header = data[:end].decode("ascii").splitlines()
if "format binary_little_endian 1.0" not in header:
    sys.exit(print("n/a (not binary little-endian)"))
count, props, element = 0, 0, None
for line in header:
    w = line.split()
    if w[:2] == ["element", "vertex"]:
        element, count = "vertex", int(w[2])
    elif w[:1] == ["element"]:
        element = w[1]
    elif w[:1] == ["property"] and element == "vertex":
        if w[1] != "float":
            sys.exit(print("n/a (non-float vertex property)"))
        props += 1
lo, hi = [float("inf")] * 3, [float("-inf")] * 3
for v in struct.iter_unpack("<%df" % props, data[end:end + 4 * props * count]):
    for i in range(3):
        if v[i] < lo[i]: lo[i] = v[i]
        if v[i] > hi[i]: hi[i] = v[i]
print("[%.4g, %.4g, %.4g] to [%.4g, %.4g, %.4g]" % (*lo, *hi))
EOF
}

# Best wall-clock seconds of $runs runs of softvdb mesh at voxel size $1, extra args after.
time_softvdb() {
    local h="$1" best="" t0 t1 s i
    shift
    for ((i = 0; i < runs; i++)); do
        t0="$(now)"
        "$softvdb" mesh "$scene" --voxel-size "$h" -o "$tmp/out.ply" -q "$@"
        t1="$(now)"
        s="$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')"
        if [[ -z "$best" ]] || awk -v s="$s" -v b="$best" 'BEGIN { exit !(s < b) }'; then best="$s"; fi
    done
    echo "$best"
}

threads="$(nproc 2> /dev/null || echo '?')"
echo "scene    $scene"
echo "softvdb  $softvdb ($("$softvdb" --version 2>&1 | head -n 1)), $threads cores"
blender_version=""
if ((have_blender)); then
    blender_version="$("$blender" --version 2> /dev/null | awk '$1 == "Blender" { print $2; exit }')"
    echo "blender  $(command -v "$blender") (Blender $blender_version)"
else
    echo "blender  not found: Blender columns left empty"
fi
echo "bounds   $("$softvdb" info "$scene" | awk '$1 == "bounds" { $1 = ""; sub(/^ +/, ""); print }') (softvdb info: union of key boxes)"
echo

rows=()
for h in $voxel_sizes; do
    evals="$("$softvdb" info "$scene" --voxel-size "$h" | awk '$1 == "voxels" { print $2 }')"
    [[ -n "$evals" ]] || { echo "bench_mesh: no 'voxels' line from softvdb info" >&2; exit 1; }
    sv="$(time_softvdb "$h")"
    sv_mesh="$(ply_bbox "$tmp/out.ply")"
    sv1="$(time_softvdb "$h" --threads 1)"
    rate="$(awk -v e="$evals" -v s="$sv" 'BEGIN { printf "%.0f", e / s / 1e6 }')"
    rate1="$(awk -v e="$evals" -v s="$sv1" 'BEGIN { printf "%.0f", e / s / 1e6 }')"
    echo "h = $h: $evals key-voxel evaluations"
    echo "  softvdb mesh  ${sv} s on $threads threads ($rate M evaluations/s), ${sv1} s on 1 thread ($rate1 M/s)"
    echo "  softvdb mesh bbox  $sv_mesh"
    bl="" ratio="" ratio1="" bl_info=""
    if ((have_blender)); then
        "$blender" -b --factory-startup --python "$here/blender_metaballs.py" -- "$scene" "$h" \
            > "$tmp/blender.log" 2>&1 || { cat "$tmp/blender.log" >&2; exit 1; }
        line="$(grep '^BLENDER_METABALL ' "$tmp/blender.log" || true)"
        [[ -n "$line" ]] || { cat "$tmp/blender.log" >&2; echo "bench_mesh: no BLENDER_METABALL line" >&2; exit 1; }
        field() { tr ' ' '\n' <<< "$line" | awk -F= -v k="$1" '$1 == k { print $2 }'; }
        bl="$(field seconds)"
        ratio="$(awk -v b="$bl" -v s="$sv" 'BEGIN { printf "%.1f", b / s }')"
        ratio1="$(awk -v b="$bl" -v s="$sv1" 'BEGIN { printf "%.1f", b / s }')"
        bl_info="$(field vertices) vertices, $(field faces) faces, $(field elements) elements"
        echo "  blender       ${bl} s ($bl_info; $(grep -c '^BLENDER_RUN ' "$tmp/blender.log") run(s))"
        echo "  blender bbox  [$(field bbox_min | sed 's/,/, /g')] to [$(field bbox_max | sed 's/,/, /g')]"
        awk -v b="$bl" -v s="$sv" -v s1="$sv1" 'BEGIN {
            if (b >= s) printf "  softvdb is %.1fx faster than Blender", b / s
            else printf "  softvdb is %.1fx SLOWER than Blender", s / b
            printf " (Blender / softvdb on 1 thread: %.1f)\n", b / s1 }'
        ratio="${ratio}×" ratio1="${ratio1}×"
    fi
    rows+=("| $h | $evals | $sv | $rate | $sv1 | ${bl:-–} | ${ratio:-–} | ${ratio1:-–} |")
    echo
done

echo "| voxel size | key-voxel evaluations | softvdb mesh s ($threads threads) | M evaluations/s | softvdb s (1 thread) | Blender${blender_version:+ $blender_version} metaball s | Blender / softvdb | Blender / softvdb (1 thread) |"
echo "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
printf '%s\n' "${rows[@]}"
