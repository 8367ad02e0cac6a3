#!/usr/bin/env bash
# The main job on the bundled demo session (datasets/demo/README.md): one simulated IMU500 taken
# through the three stages as a lab would. Simulated logs go to DIR/sim/<stage>/, results to DIR
# (default out/demo):
#   1 calibration:       accel_calibration.json (12 static poses), gyro_calibration.json (EVO-20M)
#   2 characterization:  noise.json, allan.csv, imu.yaml (paper Tables 3-4)
#   3 alignment:         inspect.json, alignment.json, alignment.csv, preprocessing.csv (Tables 6-8)
#   report:              report.pdf and figures/*.png, rendered without a display
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/demo}"
inswb="${INSWB:-build/app/inswb}"   # the ctest entries pass the built binary
demo=datasets/demo
profile=devices/profiles/imu500.yaml
site=(--lat 23.0293 --lon 120.2203 --height 30)
for s in accel_12pos gyro_run_z gyro_run_x gyro_run_y allan_static imu500_static; do
  "$inswb" simulate "$demo/$s.yaml" -o "$out/sim/$s" > /dev/null
done
echo "== stage 1: calibration"
"$inswb" calibrate accel "$out/sim/accel_12pos/accel_12pos.csv" "${site[@]}" -o "$out"
"$inswb" calibrate gyro "$out/sim/gyro_run_z/gyro_run_z.bin" "$out/sim/gyro_run_x/gyro_run_x.bin" \
  "$out/sim/gyro_run_y/gyro_run_y.bin" --plan "$demo/evo20m_plan.yaml" \
  --accel-calibration "$out/accel_calibration.json" "${site[@]}" -o "$out"
echo "== stage 2: characterization"
"$inswb" allan "$out/sim/allan_static/allan_static.bin" --profile "$profile" -o "$out"
echo "== stage 3: static initial alignment"
"$inswb" inspect "$out/sim/imu500_static/imu500_static.csv" --profile "$profile" "${site[@]}" -o "$out"
printf 't,roll,pitch,yaw\n0,1.5,-0.8,75\n' > "$out/reference.csv"   # the simulated attitude
"$inswb" align "$out/sim/imu500_static/imu500_static.csv" --profile "$profile" "${site[@]}" \
  --calibration "$out/accel_calibration.json" --calibration "$out/gyro_calibration.json" \
  --noise "$out/noise.json" --reference "$out/reference.csv" -o "$out"
echo "== report"
"$inswb" report "$out" --device "IMU500 (simulated)" --serial DEMO-001
echo "demo: results in $out (report.pdf, figures/)"
