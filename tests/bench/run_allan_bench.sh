#!/usr/bin/env bash
# Side-by-side Allan benchmark (docs/allan.md): builds, generates the 24 h log once, then runs
# each measurement in its own process. Usage: bash tests/bench/run_allan_bench.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
dir="${1:-build/bench-data}"
mkdir -p "$dir"
cmake --build build --target inswb_bench -j "$(nproc)" >/dev/null
bench=build/tests/inswb_bench
[ -f "$dir/imu500_24h.bin" ] || "$bench" generate "$dir/imu500_24h.bin"
cat "$dir/imu500_24h.bin" > /dev/null   # warm the page cache, as a lab re-running a log would have it
"$bench" allan "$dir/imu500_24h.bin"
"$bench" plain "$dir/imu500_24h.bin"
"$bench" sha "$dir/imu500_24h.bin"
"$bench" csv "$dir/imu500_30min.csv"
