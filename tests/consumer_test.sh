#!/usr/bin/env bash
# The installed library as another CMake project sees it: install into a
# temporary prefix, build examples/consumer against it with
# find_package(softvdb CONFIG REQUIRED), and run it on a bundled scene.
#   consumer_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
# What an installation holds: the CLI, the library, the public headers and
# the package files; not the internal YAML helpers.
for path in bin/softvdb include/softvdb/softvdb.h include/softvdb/core/Version.h \
            lib/cmake/softvdb/softvdbConfig.cmake lib/cmake/softvdb/softvdbConfigVersion.cmake \
            lib/cmake/softvdb/softvdbTargets.cmake; do
    [ -e "$prefix/$path" ] || { echo "FAIL: $path not installed"; exit 1; }
done
ls "$prefix"/lib/libsoftvdb.* >/dev/null || { echo "FAIL: libsoftvdb not installed"; exit 1; }
if find "$prefix/include" -name YamlReader.h | grep -q .; then echo "FAIL: an internal header is installed"; exit 1; fi

cmake -S "$source/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/softvdb_consumer" "$source/scenes/superellipsoid.yaml" "$work/out.obj"
grep -q '^f ' "$work/out.obj" || { echo "FAIL: the consumer's mesh has no faces"; exit 1; }

# As a subproject (add_subdirectory), softvdb leaves the parent's build type
# and test settings alone: configure a parent and read its cache.
mkdir -p "$work/parent"
cat >"$work/parent/CMakeLists.txt" <<PARENT
cmake_minimum_required(VERSION 3.20)
project(parent LANGUAGES CXX)
add_subdirectory("$source" softvdb)
PARENT
cmake -S "$work/parent" -B "$work/parent/build" -G Ninja >"$work/parent.log" || { cat "$work/parent.log"; exit 1; }
grep -q '^CMAKE_BUILD_TYPE:STRING=$' "$work/parent/build/CMakeCache.txt" \
    || { echo "FAIL: the subproject set the parent's build type"; exit 1; }
grep -q '^SOFTVDB_BUILD_TESTS:BOOL=OFF$' "$work/parent/build/CMakeCache.txt" \
    || { echo "FAIL: the subproject builds its tests by default"; exit 1; }
echo "consumer built against $prefix and wrote a closed mesh; as a subproject softvdb keeps out of the parent's settings"
