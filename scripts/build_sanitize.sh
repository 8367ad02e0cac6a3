#!/usr/bin/env bash
# The robustness build: clang, -fsanitize=address,undefined, and the libFuzzer targets, in
# ./build-sanitize (ccache when installed).
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
CC=clang CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DINSWB_SANITIZE=ON -DINSWB_FUZZ=ON "${launcher[@]}" "$@"
cmake --build build-sanitize -j "$(nproc)"
