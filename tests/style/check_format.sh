#!/bin/sh
# The C++ sources as clang-format (the repository's .clang-format) writes them: a file that is not
# fails the test and the diff says where. Fix with: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -eu
clang_format=$1
cd "$2"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  files=$(git ls-files '*.cpp' '*.hpp' '*.h')
else
  files=$(find align app calib devices rotation_table tests -name '*.cpp' -o -name '*.hpp' -o -name '*.h')
fi
status=0
for f in $files; do
  if ! "$clang_format" --dry-run --Werror "$f" 2>/dev/null; then
    echo "not clang-formatted: $f"
    "$clang_format" "$f" | diff -u "$f" - | head -20 || true
    status=1
  fi
done
exit $status
