#!/usr/bin/env bash
# The Python module against the command line for the same work, whole
# processes on 2 threads, the two in turn (A B A B ...), median wall time:
#   * meshing scenes/large.yaml at h = 0.125 (5 pairs);
#   * meshing 1 M particles (the first SPH frame tiled, r = 0.025, cell r/2,
#     threshold 0.6): the command line reads the VTK file, Python hands the
#     same positions over as a numpy array (3 pairs).
# Each pair writes the same bytes (checked). "Start aside" subtracts the
# median cost of starting python3 and importing softvdb and numpy.
#   bench/bench_python.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
build=$(realpath "$1")
work=${2:-$(mktemp -d)}
here=$(cd "$(dirname "$0")" && pwd)
root=$here/..
softvdb=$build/apps/softvdb
py=/usr/bin/python3
export PYTHONPATH=$build/python
mkdir -p "$work"
cd "$work"

wall() { # wall CMD...: the wall seconds of one run
    /usr/bin/time -f '%e' -o t.txt "$@" >/dev/null 2>&1
    cat t.txt
}
median() { sort -n | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

# compare NAME RUNS 'CLI COMMAND' 'PYTHON SOURCE' CLI_OUT PY_OUT
compare() {
    local name=$1 runs=$2 cli=$3 source=$4 cli_out=$5 py_out=$6 i
    local cli_times=() py_times=() start_times=()
    for i in $(seq "$runs"); do
        cli_times+=("$(wall bash -c "$cli")")
        py_times+=("$(wall "$py" -c "$source")")
        start_times+=("$(wall "$py" -c 'import numpy, softvdb')")
    done
    cmp -s "$cli_out" "$py_out" || { echo "FAIL: $name: Python's file differs from the command line's"; exit 1; }
    local c p s
    c=$(printf '%s\n' "${cli_times[@]}" | median)
    p=$(printf '%s\n' "${py_times[@]}" | median)
    s=$(printf '%s\n' "${start_times[@]}" | median)
    echo "## $name (median of $runs pairs; same bytes)"
    echo "command line  $c s"
    echo "Python        $p s (python3 + import: $s s)"
    awk -v c="$c" -v p="$p" -v s="$s" \
        'BEGIN { printf "Python / command line: %.3fx, start aside: %.3fx\n", p / c, (p - s) / c }'
}

compare "scenes/large.yaml, mesh at h = 0.125" 5 \
    "'$softvdb' mesh '$root/scenes/large.yaml' --voxel-size 0.125 --threads 2 -q -o cli.ply" \
    "import softvdb; softvdb.mesh(softvdb.read_scene('$root/scenes/large.yaml'), voxel_size=0.125, threads=2).write('py.ply')" \
    cli.ply py.ply

"$py" "$here/tile_particles.py" "$root/tests/data/particles/double_dam_break_frame_01_4732_particles.vtk" tile.vtk \
    --count 1000000 >/dev/null
"$py" - <<'PY'
import re
import numpy as np
data = open("tile.vtk", "rb").read()
m = re.search(rb"POINTS (\d+) float\n", data)
n = int(m.group(1))
np.save("tile.npy", np.frombuffer(data, ">f4", 3 * n, m.end()).reshape(n, 3).astype(np.float32))
PY
r=0.025 h=0.0125 t=0.6
compare "$(
    "$py" -c 'import numpy; print(len(numpy.load("tile.npy")))'
) particles from a numpy array, mesh" 3 \
    "'$softvdb' mesh tile.vtk --particle-radius $r --voxel-size $h --magic $t --threads 2 -q -o cli_particles.ply" \
    "import numpy, softvdb; p = numpy.load('tile.npy'); s = softvdb.particles(p, radius=$r, magic=$t, voxel_size=$h, threads=2); softvdb.mesh(s, threads=2).write('py_particles.ply')" \
    cli_particles.ply py_particles.ply
