# Two hours static for Allan characterization: white noise, bias instability (flicker) and a
# little rate random walk, written in the binary layout.
schema_version: 1
description: IMU500 long static log for Allan variance
seed: 31
profile: ../../devices/profiles/imu500.yaml
site: {lat_deg: 23.0293, lon_deg: 120.2203, h_m: 30.0}
output: {format: bin, file: imu500_allan_2h.bin}
motion:
  kind: static
  duration_s: 7200
noise:
  gyro: {rrw_deg_h_rth: 0.05, flicker_band_s: [0, 5000]}
  accel: {rrw_ug_rth: 2, flicker_band_s: [0, 5000]}
