#!/usr/bin/env bash
# Digests of every output of every bundled scene: run before and after a
# change that must not alter behaviour (a refactor) and diff the two lists.
#   tools/output_digests.sh BINARY [SCENES_DIR] > digests.txt
# Each scene is run through info, vdb, mesh (OBJ and PLY, adaptivity 0 and
# 0.5) and render (exact, guided and mesh) at its own voxel size; larva rigs first go
# through `worm`, and three of their frames are processed. Needs sha256sum.
set -euo pipefail
softvdb=$(realpath "$1")
scenes=$(realpath "${2:-$(dirname "$0")/../scenes}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
digest() { (cd "$work" && sha256sum "$@"); }

run_scene() {  # run_scene NAME SCENE [FRAME OPTIONS...]
    local name=$1 scene=$2; shift 2
    "$softvdb" info "$scene" "$@" >"$work/$name.info"
    "$softvdb" vdb "$scene" "$@" -q -o "$work/$name.vdb"
    "$softvdb" mesh "$scene" "$@" -q -o "$work/$name.obj"
    "$softvdb" mesh "$scene" "$@" -q --adaptivity 0.5 -o "$work/$name.ply"
    "$softvdb" render "$scene" "$@" -q --resolution 320x180 --samples 4 --surface exact -o "$work/$name.exr"
    "$softvdb" render "$scene" "$@" -q --resolution 320x180 --samples 4 --surface guided -o "$work/$name.guided.exr"
    "$softvdb" render "$scene" "$@" -q --resolution 320x180 --surface mesh -o "$work/$name.mesh.exr"
    # info's first line names the scene by path; the rest is the content.
    sed -i 1d "$work/$name.info"
    digest "$name.info" "$name.vdb" "$name.obj" "$name.ply" "$name.exr" "$name.guided.exr" "$name.mesh.exr"
}

for scene in "$scenes"/*.yaml "$scenes"/*.key; do
    name=$(basename "$scene")
    case "$name" in
    *.rig.yaml)
        # Relative names inside the work folder: the VDB metadata records the
        # scene path as given, and the folder's name changes from run to run.
        (cd "$work" && "$softvdb" worm "$scene" -q -o "$name.crawl.yaml")
        # The crawl scene's text names its rig by path in the description.
        grep -v '^description' "$work/$name.crawl.yaml" >"$work/$name.crawl.body"
        digest "$name.crawl.body"
        for frame in 1 13 25; do (cd "$work" && run_scene "$name.$frame" "$name.crawl.yaml" --frame "$frame"); done
        ;;
    *) run_scene "$name" "$scene" ;;
    esac
done
