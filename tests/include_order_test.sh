#!/usr/bin/env bash
# The library's layering, checked: each stage folder of lib/softvdb/ may
# include only itself and the stages before it in this order, and each
# third-party library is included by its one adapter. Usage:
#   include_order_test.sh LIB_DIR      (LIB_DIR = lib/softvdb)
set -u
lib=$1
# The allowed order, stated once (docs/architecture.md repeats it).
stages=(core field scene grid render io anim pipeline farm)

rank() {
    local i
    for i in "${!stages[@]}"; do [ "${stages[$i]}" = "$1" ] && { echo "$i"; return; }; done
    echo -1
}

failed=0
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }

# Every folder is a known stage.
for dir in "$lib"/*/; do
    stage=$(basename "$dir")
    [ "$(rank "$stage")" -ge 0 ] || fail "$stage/ is not a stage in the order (${stages[*]})"
done

# Includes run downward.
while IFS= read -r file; do
    rel=${file#$lib/}
    stage=${rel%%/*}  # the stage folder; units in its subfolders (field/shapes/) belong to it
    own=$(rank "$stage")
    while IFS= read -r line; do
        target=$(sed -E 's|.*#include [<"]softvdb/([a-z]+)/.*|\1|' <<<"$line")
        [ "$(rank "$target")" -ge 0 ] || { fail "${file#$lib/}: includes unknown stage $target"; continue; }
        if [ "$(rank "$target")" -gt "$own" ]; then
            fail "${file#$lib/}: $stage includes $target, a later stage: $line"
        fi
    done < <(grep -E '#include [<"]softvdb/[a-z]+/' "$file")
done < <(find "$lib" -mindepth 2 -name '*.h' -o -mindepth 2 -name '*.cpp' -o -mindepth 2 -name '*.h.in')

# Each third-party library behind its one adapter (paths relative to lib/softvdb).
adapter() {  # adapter PATTERN ALLOWED-FILE...
    local pattern=$1; shift
    while IFS= read -r file; do
        local rel=${file#$lib/} ok=0 allowed
        for allowed in "$@"; do [ "$rel" = "$allowed" ] && ok=1; done
        [ "$ok" -eq 1 ] || fail "$rel includes $pattern outside its adapter ($*)"
    done < <(grep -rlE "#include [<\"]($pattern)" "$lib")
}
adapter 'embree3/' render/RayScene.cpp
adapter 'Imf|Imath|ImathBox|half\.h|Iex' io/ExrIO.cpp
adapter 'yaml-cpp/' scene/YamlReader.h
adapter 'murmurhash\.h' render/Cryptomatte.cpp
adapter 'CLI/'
adapter 'sleef\.h' core/Libm.cpp
# The elementary functions through core/Libm.h, whose bits do not depend on
# the CPU: never glibc's pow, exp, log, sin, cos, tan or atan (nor their
# float forms), which choose a code path by the CPU at run time.
while IFS= read -r hit; do
    fail "${hit#$lib/}: call core/Libm.h's function instead"
done < <(grep -rnE '(std::|[^a-z_:.>])(pow|exp|log|sin|cos|tan|atan|atan2|asin|acos|sincos)f?\(' "$lib" \
    --include='*.h' --include='*.cpp' | grep -v '^[^:]*core/Libm\.' | grep -vE ':[0-9]+:\s*(//|/?\*)' | grep -E 'std::|[ (=*/+-](pow|exp|log|sin|cos|tan|atan|atan2|asin|acos|sincos)f?\(')
# OpenVDB's tools are template-heavy: only in .cpp files, never in a header.
while IFS= read -r file; do
    fail "${file#$lib/} includes openvdb/tools/ in a header"
done < <(grep -rlE '#include [<"]openvdb/tools/' "$lib" --include='*.h')

[ "$failed" -eq 0 ] && echo "include order: ${stages[*]}; adapters in place"
[ "$failed" -eq 0 ]
