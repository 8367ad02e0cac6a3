#!/usr/bin/env bash
# Builds inswb and runs the whole test suite; ctest prints its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# No display is needed or wanted: reports render off-screen.
env -u DISPLAY ctest --test-dir build --output-on-failure -j "$(nproc)"
