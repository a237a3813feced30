#!/usr/bin/env bash
# `pip install .` as a Python user runs it: into a fresh virtual environment
# (Debian's numpy seen through --system-site-packages), scikit-build-core and
# pybind11 fetched by pip from PyPI, the module built by the same CMake
# build. The installed module must mesh a bundled scene to the command line's
# bytes. Skips (77) only where PyPI cannot be reached.
#   pip_install_test.sh SOURCE_DIR SOFTVDB_CLI
set -eu
source=$(realpath "$1")
cli=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
pip=$work/venv/bin/pip
if ! "$pip" download -q --no-deps -d "$work/probe" scikit-build-core >"$work/probe.log" 2>&1; then
    echo "SKIP: PyPI cannot be reached for scikit-build-core: $(tail -1 "$work/probe.log")"
    exit 77
fi
# The source as committed and as edited, without a build folder inside it.
mkdir "$work/src"
(cd "$source" && tar --exclude='./build*' --exclude=./.git -cf - .) | tar -xf - -C "$work/src"
# The build folder inside the copy, as the tree's own build is inside the
# tree, and the compiler by CMake's name for it (c++) rather than Python's
# (x86_64-linux-gnu-g++, the same g++): the compiler cache, which hashes paths
# relative to the source and the compiler's name, then reuses what the test's
# own build compiled, and the test costs a link, not a second build.
if ! CXX=${CXX:-c++} "$pip" install -q --config-settings=build-dir=build "$work/src" >"$work/install.log" 2>&1; then
    echo "FAIL: pip install"; tail -30 "$work/install.log"; exit 1
fi
cd "$work"
"$work/venv/bin/python" - "$source/scenes/superellipsoid.yaml" <<'PY'
import sys
import softvdb
assert softvdb.__file__.startswith(sys.prefix), softvdb.__file__  # the installed copy, not a build tree
scene = softvdb.read_scene(sys.argv[1])
softvdb.mesh(scene, voxel_size=1.0).write("pip.ply")
print("softvdb", softvdb.__version__, "from", softvdb.__file__)
PY
"$cli" mesh "$source/scenes/superellipsoid.yaml" --voxel-size 1 -q -o cli.ply
cmp pip.ply cli.ply || { echo "FAIL: the pip-installed module's mesh differs from the command line's"; exit 1; }
echo "ok: pip install . builds a module that writes the command line's bytes"
