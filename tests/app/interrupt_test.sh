#!/usr/bin/env bash
# Ctrl-C during `inswb allan` leaves no result and no temporary file, and exits with 130.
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
"$inswb" simulate "$work/s.yaml" -o "$work" >/dev/null || exit 1
"$inswb" allan "$work/long.bin" -o "$work/out" >/dev/null 2>"$work/err" &
pid=$!
sleep 0.5
kill -INT "$pid"
wait "$pid"; rc=$?
if [ "$rc" -ne 130 ]; then echo "expected exit code 130 after Ctrl-C, got $rc"; cat "$work/err"; exit 1; fi
if [ -n "$(ls -A "$work/out" 2>/dev/null)" ]; then echo "files left behind:"; ls -la "$work/out"; exit 1; fi
grep -q "interrupted: nothing written" "$work/err" || { echo "no message"; exit 1; }
echo "interrupt: exit 130, nothing written"
rm -rf "$work"
