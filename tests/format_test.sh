#!/usr/bin/env bash
# The house format: every C++ file of the tree as .clang-format writes it
# (clang-format --dry-run -Werror). Exits 77 (skipped) without clang-format.
#   format_test.sh SOURCE_DIR
set -u
cd "$1" || exit 1
format=$(command -v clang-format-14 || command -v clang-format) || { echo "SKIP: clang-format is not installed (apt-get install clang-format)"; exit 77; }
files=$(git ls-files '*.cpp' '*.h' 2>/dev/null || find lib apps tests examples -name '*.cpp' -o -name '*.h')
failed=0
for f in $files; do
    if ! "$format" --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then
        echo "not formatted: $f (run: $format -i --style=file $f)"
        failed=$((failed + 1))
    fi
done
echo "$(wc -w <<<"$files") files, $failed not formatted"
[ "$failed" -eq 0 ]
