# A twelve-position static accelerometer session (each axis up and down, plus six tilted
# poses), 20 s holds, the IMU turned by hand at 30 deg/s between poses.
schema_version: 1
description: IMU500 multi-position accelerometer calibration session
seed: 11
profile: ../../devices/profiles/imu500.yaml
site: {lat_deg: 23.0293, lon_deg: 120.2203, h_m: 30.0}
output: {format: csv, file: accel_12pos.csv}
motion:
  kind: multi_position
  rotation_rate_deg_s: 30
  rotation_accel_deg_s2: 90
  poses:
    - {roll_deg: 0, pitch_deg: 0, yaw_deg: 0, hold_s: 20}
    - {roll_deg: 180, pitch_deg: 0, yaw_deg: 0, hold_s: 20}
    - {roll_deg: 90, pitch_deg: 0, yaw_deg: 0, hold_s: 20}
    - {roll_deg: -90, pitch_deg: 0, yaw_deg: 0, hold_s: 20}
    - {roll_deg: 0, pitch_deg: 89, yaw_deg: 0, hold_s: 20}
    - {roll_deg: 0, pitch_deg: -89, yaw_deg: 0, hold_s: 20}
    - {roll_deg: 45, pitch_deg: 30, yaw_deg: 10, hold_s: 20}
    - {roll_deg: -45, pitch_deg: 30, yaw_deg: 100, hold_s: 20}
    - {roll_deg: 135, pitch_deg: -30, yaw_deg: 200, hold_s: 20}
    - {roll_deg: -135, pitch_deg: -30, yaw_deg: 300, hold_s: 20}
    - {roll_deg: 60, pitch_deg: 60, yaw_deg: 45, hold_s: 20}
    - {roll_deg: -60, pitch_deg: -60, yaw_deg: 135, hold_s: 20}
errors:
  accel:
    bias_ug: [350, -210, 480]
    scale_factor_ppm: [800, -650, 300]
    misalignment_arcsec: [[0, 0, 0], [45, 0, 0], [-30, 60, 0]]
