#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 60) on a copy of its seed corpus, in
# ./build-sanitize/fuzz-work. A crash is saved there as crash-*: add it to
# tests/fuzz/corpus/<target>/ (so CI replays it) and fix the reader.
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"; shift || true
[ -x build-sanitize/tests/fuzz/fuzz_csv ] || bash scripts/build_sanitize.sh
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(csv columns kfgins psins bin reference profile scenario plan calibration noise session unit_history novatel rosbag site mcap cdr)
fi
export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
for t in "${targets[@]}"; do
  work="build-sanitize/fuzz-work/$t"
  mkdir -p "$work/corpus"
  cp -n tests/fuzz/corpus/"$t"/* "$work/corpus/" 2>/dev/null || true
  echo "== fuzz_$t for ${seconds} s"
  (cd "$work" && ../../tests/fuzz/fuzz_"$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 corpus)
done
