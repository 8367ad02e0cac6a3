#!/usr/bin/env bash
# One interrupt policy for every command (issue "Foreign data" §5): Ctrl-C during `simulate`,
# `allan`, `apply`, `run` and `report` exits with 130, leaves no temporary file, and keeps the
# earlier results of the same output folder byte for byte. For `report` this also pins that the
# dlopen'd report module sees the executable's cancel flag, not a copy of its own.
set -u
inswb="$1"; work="$2"
rm -rf "$work" && mkdir -p "$work"
cat > "$work/s.yaml" <<YAML
schema_version: 1
seed: 3
rate_hz: 600
site: {lat_deg: 23}
output: {format: bin, file: long.bin}
motion: {kind: static, duration_s: 21600}
noise: {gyro: {arw_deg_rth: 0.007}, accel: {vrw_mps_rth: 0.03}}
YAML
sed -e 's/duration_s: 21600/duration_s: 120/' -e 's/long.bin/short.bin/' "$work/s.yaml" > "$work/short.yaml"
"$inswb" simulate "$work/s.yaml" -o "$work" >/dev/null || exit 1
"$inswb" simulate "$work/short.yaml" -o "$work" >/dev/null || exit 1

# Earlier results in the output folders, to be kept intact.
"$inswb" allan "$work/short.bin" -o "$work/out" >/dev/null 2>&1 || exit 1
mkdir -p "$work/sim2" && echo "earlier" > "$work/sim2/truth.json"
"$inswb" demo -o "$work/demo" --no-db >/dev/null 2>&1 || exit 1   # a report of 23 figures, about 5 s
before=$(cd "$work" && find out sim2 demo -type f -exec sha256sum {} + | sort)

interrupt() {  # name, then the command
  local name="$1"; shift
  "$@" >/dev/null 2>"$work/err" &
  local pid=$!
  sleep "${DELAY:-0.5}"
  kill -INT "$pid"
  wait "$pid"; local rc=$?
  if [ "$rc" -ne 130 ]; then echo "$name: expected exit code 130 after Ctrl-C, got $rc"; cat "$work/err"; exit 1; fi
  grep -q "interrupted: nothing written" "$work/err" || { echo "$name: no message"; cat "$work/err"; exit 1; }
  local left
  # The session runner's lock file (DIR/.inswb-run.lock) stays by design: removing an flock'ed
  # file races with the next run that opened it (docs/sessions.md). Anything else is left over.
  left=$(find "$work" \( -name '*.inswb-*' -o -name '.*inswb*' \) ! -name '.inswb-run.lock')
  if [ -n "$left" ]; then echo "$name: temporary files left behind: $left"; exit 1; fi
  echo "$name: exit 130, nothing written"
}
interrupt allan "$inswb" allan "$work/long.bin" -o "$work/out"
interrupt simulate "$inswb" simulate "$work/s.yaml" -o "$work/sim2"
cat > "$work/cal.json" <<JSON
{"schema_version": 1, "sensor": "accelerometer", "input_unit": "m/s^2", "sensitivity_counts_per_mps2": 1.0,
 "bias": [0, 0, 0], "scale_factor": [0, 0, 0], "misalignment": [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
 "correction_matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
 "sigma": {"bias": [1e-4, 1e-4, 1e-4], "scale_factor": [1e-5, 1e-5, 1e-5], "misalignment": {"yx": 1e-5, "zx": 1e-5, "zy": 1e-5}}}
JSON
DELAY=1.5 interrupt apply "$inswb" apply "$work/long.bin" --calibration "$work/cal.json" -o "$work/out/corrected.csv"

# A session interrupted during its Allan stage: exit 130, no result of the stage, no temporary file.
# 1 s in: the 6 h log's Allan stage takes about 2 s on a 2-core machine since the mapped checks.
printf 'schema_version: 1\nunit: {serial: INT-1}\nsite: {lat_deg: 23}\nstages:\n  allan: {log: long.bin}\n  report: {enabled: false}\n' > "$work/session.yaml"
DELAY=1 interrupt run "$inswb" run "$work/session.yaml" -o "$work/session" --no-db
[ ! -e "$work/session/noise.json" ] || { echo "run: noise.json written by an interrupted stage"; exit 1; }

# 1.5 s in: the module is loaded and the figures are being rendered. At 300 dpi the demo's report
# takes about 4.3 s on a quiet 2-core machine; at the default 150 dpi it takes 1.6 s, so the
# interrupt could come after the end.
DELAY=1.5 interrupt report env -u DISPLAY "$inswb" report "$work/demo" --dpi 300

after=$(cd "$work" && find out sim2 demo -type f -exec sha256sum {} + | sort)
if [ "$before" != "$after" ]; then echo "earlier results changed:"; diff <(echo "$before") <(echo "$after"); exit 1; fi
echo "interrupt: every command exits 130, earlier results intact"
rm -rf "$work"
