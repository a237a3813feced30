#!/usr/bin/env bash
# The default renderer (--surface auto, which takes the guided or the exact
# route), the guided route and the exact march against --surface mesh
# (which includes its own meshing), whole processes, all four in the same
# run, on every bundled scene and on the suite of user-like scenes in bench/scenes/: each rendered at RESOLUTION
# (960x540) with SAMPLES (16) samples and 8 ambient-occlusion rays (the
# scene's own lights, camera and ground). Prints one row per scene: seconds
# for each and the ratios to the mesh.
#   bench/bench_direct_vs_mesh.sh [BINARY] [RUNS]
#   RESOLUTION=480x270 SAMPLES=4 bench/bench_direct_vs_mesh.sh
# Needs /usr/bin/python3 with python3-yaml (to set the render settings).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
softvdb=$(realpath "${1:-$here/../build/apps/softvdb}")
runs=${2:-1}
resolution=${RESOLUTION:-960x540}
samples=${SAMPLES:-16}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A copy of each still scene with render {samples: SAMPLES, ambient_occlusion: 8}.
prepare() {  # SCENE OUT
    /usr/bin/python3 - "$1" "$2" "$samples" <<'PY'
import sys, yaml
scene = yaml.safe_load(open(sys.argv[1]))
render = scene.setdefault("render", {})
render["samples"], render["ambient_occlusion"] = int(sys.argv[3]), 8
scene.pop("description", None)
yaml.safe_dump(scene, open(sys.argv[2], "w"), default_flow_style=None, sort_keys=False)
PY
}

best() {  # the best wall time of RUNS runs of a command, in seconds
    local best="" t start
    for _ in $(seq "$runs"); do
        start=$(date +%s.%N)
        "$@" >"$work/last.txt" 2>&1 || { echo "failed: $*" >&2; exit 1; }
        t=$(echo "$(date +%s.%N) - $start" | bc)
        if [ -z "$best" ] || [ "$(echo "$t < $best" | bc)" -eq 1 ]; then best=$t; fi
    done
    printf '%.2f' "$best"
}

printf '| scene | default s (route) | guided s | exact s | mesh s | default / mesh | guided / mesh | exact / mesh |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n'
for scene in "$here"/../scenes/*.yaml "$here"/scenes/*.yaml; do
    case "$scene" in *.rig.yaml) continue ;; esac
    name=$(basename "$scene" .yaml)
    prepare "$scene" "$work/$name.yaml"
    render() { best "$softvdb" render "$work/$name.yaml" --resolution "$resolution" -o "$work/out.exr" "$@"; }
    default=$(render)
    # The route the default (auto) took, from the summary line.
    if grep -q 'exact march over' "$work/last.txt"; then route=exact; else route=guided; fi
    guided=$(render --surface guided)
    exact=$(render --surface exact)
    mesh=$(render --surface mesh)
    printf '| %s | %s (%s) | %s | %s | %s | %.2f | %.2f | %.2f |\n' "$name" "$default" "$route" "$guided" "$exact" \
        "$mesh" "$(echo "$default / $mesh" | bc -l)" "$(echo "$guided / $mesh" | bc -l)" "$(echo "$exact / $mesh" | bc -l)"
done
