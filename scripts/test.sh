#!/usr/bin/env bash
# Builds inswb and runs the whole test suite, twice: the Release build (every test, the report
# rendered off-screen), then a clang build with AddressSanitizer, UndefinedBehaviorSanitizer and
# the libFuzzer targets (every test but the report's rendering, and the fuzz corpora replayed).
# ctest prints its summary for each. INSWB_SKIP_SANITIZE=1 runs the first only.
set -euo pipefail
cd "$(dirname "$0")/.."
# ctest's pg.stop stops the history tests' PostgreSQL cluster; an interrupted ctest leaves it running.
stop_pg_clusters() {
  local dir
  for dir in build/tests/pg build-sanitize/tests/pg; do bash tests/support/pg_cluster.sh stop "$dir" || true; done
}
trap stop_pg_clusters EXIT
bash scripts/build.sh
# No display is needed or wanted: reports render off-screen.
env -u DISPLAY ctest --test-dir build --output-on-failure -j "$(nproc)"
if [ "${INSWB_SKIP_SANITIZE:-0}" = 1 ]; then exit 0; fi
bash scripts/build_sanitize.sh
# Mesa and fontconfig leak inside their own code (tests/sanitizer/lsan.supp); a sanitizer report
# anywhere else fails the test. Left to the Release build above: the report tests (they render
# through Mesa's llvmpipe, slow and leaky under ASan), and the Monte Carlo honesty tests and the
# 6 h interrupt test, which take minutes each under ASan and run the same code as the tests kept,
# and the history's eight-process bar (HistoryServerBar: the full demo with its report, so it goes
# with the report tests).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
env -u DISPLAY ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)" -E "Report|cli\.demo|cli\.allan_ctrl_c|Honest|HistoryServerBar"
