#!/usr/bin/env bash
# Direct rendering against --surface mesh (which includes its own meshing),
# whole processes, both in the same run, on every bundled scene and on the
# suite of user-like scenes in bench/scenes/: each rendered at 960×540 with
# 16 samples and 8 ambient-occlusion rays (the scene's own lights, camera
# and ground). Prints one row per scene: seconds for each and their ratio.
#   bench/bench_direct_vs_mesh.sh [BINARY] [RUNS]
# Needs /usr/bin/python3 with python3-yaml (to set the render settings).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
softvdb=$(realpath "${1:-$here/../build/apps/softvdb}")
runs=${2:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A copy of each still scene with render {samples: 16, ambient_occlusion: 8}.
prepare() {  # SCENE OUT
    /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, yaml
scene = yaml.safe_load(open(sys.argv[1]))
render = scene.setdefault("render", {})
render["samples"], render["ambient_occlusion"] = 16, 8
scene.pop("description", None)
yaml.safe_dump(scene, open(sys.argv[2], "w"), default_flow_style=None, sort_keys=False)
PY
}

best() {  # the best wall time of RUNS runs of a command, in seconds
    local best="" t start
    for _ in $(seq "$runs"); do
        start=$(date +%s.%N)
        "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
        t=$(echo "$(date +%s.%N) - $start" | bc)
        if [ -z "$best" ] || [ "$(echo "$t < $best" | bc)" -eq 1 ]; then best=$t; fi
    done
    printf '%.2f' "$best"
}

printf '| scene | direct s | mesh s | direct / mesh |\n| --- | ---: | ---: | ---: |\n'
for scene in "$here"/../scenes/*.yaml "$here"/scenes/*.yaml; do
    case "$scene" in *.rig.yaml) continue ;; esac
    name=$(basename "$scene" .yaml)
    prepare "$scene" "$work/$name.yaml"
    direct=$(best "$softvdb" render "$work/$name.yaml" --resolution 960x540 -o "$work/d.exr" -q)
    mesh=$(best "$softvdb" render "$work/$name.yaml" --resolution 960x540 --surface mesh -o "$work/m.exr" -q)
    printf '| %s | %s | %s | %.2f |\n' "$name" "$direct" "$mesh" "$(echo "$direct / $mesh" | bc -l)"
done
