#!/usr/bin/env bash
# Fine-alignment benchmark (docs/alignment.md "Speed"): 600 s of IMU500 at 600 Hz.
# Usage: bash tests/bench/run_align_bench.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --build build --target inswb_align_bench -j "$(nproc)" >/dev/null
build/tests/inswb_align_bench --benchmark_counters_tabular=true
