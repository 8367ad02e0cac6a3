# Demo session, stage 3: the paper's IMU500 (Table 1 noise) static for 10 minutes at Tainan
# (the paper's test site, North Dist., Tainan City), tilted slightly and facing 75 deg.
schema_version: 1
description: IMU500 static alignment log, 600 Hz, 600 s
seed: 20240601
profile: ../../devices/profiles/imu500.yaml      # rate 600 Hz, noise from the spec sheet
site: {lat_deg: 23.0293, lon_deg: 120.2203, h_m: 30.0}
output: {format: csv, file: imu500_static.csv}
motion:
  kind: static
  duration_s: 600
  attitude_deg: {roll: 1.5, pitch: -0.8, yaw: 75.0}
errors:                    # the same unit in every session of the demo (datasets/demo/README.md)
  gyro:
    bias_deg_h: [0.8, -0.5, 0.3]
    scale_factor_ppm: [120, -80, 50]
    misalignment_arcsec: [[0, 20, -15], [10, 0, 30], [-25, 5, 0]]
  accel:
    bias_ug: [150, -90, 60]
    scale_factor_ppm: [200, 150, -100]
    misalignment_arcsec: [[0, 0, 0], [45, 0, 0], [-30, 60, 0]]
noise:                     # quieter than the spec sheet, as delivered units are (README): 70 % of it
  gyro: {arw_deg_rth: 0.005, bias_instability_deg_h: 0.21}
  accel: {vrw_mps_rth: 0.02, bias_instability_ug: 14}
