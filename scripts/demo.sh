#!/usr/bin/env bash
# The main job on the bundled demo session, until `inswb demo` runs every stage: simulate the
# IMU500 static log, inspect it, characterize its noise against the spec sheet (paper Tables 3
# and 4), and align it (paper §2.3–2.4, Tables 6–8). Output in out/demo (or the folder given as $1).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/demo}"
inswb=build/app/inswb
"$inswb" simulate datasets/demo/imu500_static.yaml -o "$out"
"$inswb" inspect "$out/imu500_static.csv" --profile devices/profiles/imu500.yaml \
  --lat 23.0293 --lon 120.2203 --height 30 -o "$out"
"$inswb" allan "$out/imu500_static.csv" --profile devices/profiles/imu500.yaml -o "$out"
# The static alignment of the paper with the noise model just measured, against the true attitude.
printf 't,roll,pitch,yaw\n0,1.5,-0.8,75\n' > "$out/reference.csv"
"$inswb" align "$out/imu500_static.csv" --profile devices/profiles/imu500.yaml --noise "$out/noise.json" \
  --lat 23.0293 --lon 120.2203 --height 30 --reference "$out/reference.csv" -o "$out"
echo "demo: results in $out (imu500_static.csv, truth.json, inspect.json, noise.json, allan.csv, imu.yaml,"
echo "      alignment.json, alignment.csv, preprocessing.csv)"
