#!/usr/bin/env bash
# Times whole processes, in one run, on the large scene at its 1280×720 camera,
# 1 sample, shadows and ground on:
#   1. softvdb render SCENE (field build included), direct and --surface mesh;
#   2. vdb_render on the project's own exported `surface` level set (diffuse
#      shader, same camera and resolution), alone and with the export timed in;
#   3. POV-Ray's blob on the keys it holds exactly (n = 2 superellipsoids, quartic),
#      against softvdb on the same subset.
# Prints a markdown table of seconds and ratios (peer / softvdb).
#
# Usage: bench/bench_render.sh [SOFTVDB_BINARY] [SCENE]; RUNS=3 by default.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
softvdb="${1:-build/apps/softvdb}"
scene="${2:-scenes/large.yaml}"
runs="${RUNS:-3}"
[[ -x "$softvdb" ]] || { echo "bench_render: no softvdb binary at $softvdb (build first)" >&2; exit 1; }
tmp="$(mktemp -d "${TMPDIR:-/tmp}/bench_render.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

# least A B: the smaller of two numbers; B when A is empty.
least() { if [[ -z "$1" ]] || (( $(echo "$2 < $1" | bc -l) )); then echo "$2"; else echo "$1"; fi; }

# best_of CMD...: the least wall-clock seconds of $runs runs.
best_of() {
    local best="" t0 t1
    for _ in $(seq "$runs"); do
        t0=$(date +%s.%N); "$@" > /dev/null 2>&1; t1=$(date +%s.%N)
        best=$(least "$best" "$(echo "$t1 - $t0" | bc -l)")
    done
    printf '%.3f' "$best"
}
ratio() { printf '%.2f' "$(echo "$1 / $2" | bc -l)"; }

read -r width height hfov px py pz lx ly lz < <(/usr/bin/python3 - "$scene" <<'PY'
import math, sys, yaml
c = yaml.safe_load(open(sys.argv[1]))["camera"]
w, h = c["resolution"]
hfov = 2 * math.degrees(math.atan(math.tan(math.radians(c["fov"]) / 2) * w / h))
print(w, h, hfov, *c["position"], *c["look_at"])
PY
)
echo "scene $scene at ${width}x${height}, best of $runs"

mesh=$(best_of "$softvdb" render "$scene" -o "$tmp/mesh.exr" -q --samples 1 --surface mesh)

rows=()
if command -v vdb_render > /dev/null; then
    "$softvdb" vdb "$scene" -o "$tmp/scene.vdb" -q
    # softvdb and vdb_render alternate, run by run, so that drifts in the
    # machine's speed fall on both alike.
    direct="" vdb=""
    for _ in $(seq "$runs"); do
        d=$(runs=1 best_of "$softvdb" render "$scene" -o "$tmp/direct.exr" -q --samples 1)
        v=$(runs=1 best_of vdb_render "$tmp/scene.vdb" "$tmp/vdb_render.exr" -name surface -res "${width}x${height}" \
            -translate "$px,$py,$pz" -lookat "$lx,$ly,$lz" -up 0,1,0 -fov "$hfov" -shader diffuse -samples 1)
        direct=$(least "$direct" "$d")
        vdb=$(least "$vdb" "$v")
    done
    export_s=$(best_of "$softvdb" vdb "$scene" -o "$tmp/scene2.vdb" -q)
    pipeline=$(echo "$export_s + $vdb" | bc -l)
    echo "softvdb render (direct): $direct s;  (--surface mesh): $mesh s"
    echo "vdb_render (surface level set, diffuse): $vdb s; softvdb vdb export first: $export_s s"
    rows+=("| vdb_render on the exported level set (diffuse; no shadows, no ground; export not counted) | $vdb | $direct | $(ratio "$vdb" "$direct")× |")
    rows+=("| scene to image through vdb_render: softvdb vdb + vdb_render | $(printf '%.3f' "$pipeline") | $direct | $(ratio "$pipeline" "$direct")× |")
else
    direct=$(best_of "$softvdb" render "$scene" -o "$tmp/direct.exr" -q --samples 1)
    echo "softvdb render (direct): $direct s;  (--surface mesh): $mesh s"
    echo "vdb_render not installed (libopenvdb-tools): skipped"
fi

if command -v povray > /dev/null; then
    # The subset POV-Ray holds exactly, as a softvdb scene too.
    /usr/bin/python3 - "$scene" "$tmp/exact.yaml" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["keys"] = [k for k in s["keys"] if k["shape"] == "superellipsoid" and k.get("n", 2) == 2
             and k.get("kernel", "quartic") == "quartic" and "frame" not in k]
s.pop("description", None)
yaml.safe_dump(s, open(sys.argv[2], "w"))
print(f"exact subset: {len(s['keys'])} keys", file=sys.stderr)
PY
    "$here/scene_to_pov.py" "$tmp/exact.yaml" "$tmp/exact.pov" --shadows
    ours=$(best_of "$softvdb" render "$tmp/exact.yaml" -o "$tmp/exact.exr" -q --samples 1)
    pov=$(best_of povray "+I$tmp/exact.pov" "+O$tmp/exact.png" +FN -D -V -GA "+W$width" "+H$height")
    echo "POV-Ray blob: $pov s; softvdb on the same keys: $ours s"
    rows+=("| POV-Ray 3.7 blob, same $(grep -c 'sphere {' "$tmp/exact.pov") ellipsoid keys, shadows and ground | $pov | $ours | $(ratio "$pov" "$ours")× |")
else
    echo "povray not installed: skipped"
fi

echo
echo "| peer | peer s | softvdb s | peer / softvdb |"
echo "| --- | ---: | ---: | ---: |"
for row in "${rows[@]}"; do echo "$row"; done
echo "| softvdb --surface mesh (same scene) | $mesh | $direct | $(ratio "$mesh" "$direct")× |"
