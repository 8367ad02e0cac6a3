# Demo session, stage 1: the twelve-pose accelerometer calibration of the demo unit.
schema_version: 1
description: "demo, accelerometer twelve-pose session"
seed: 101
profile: ../../devices/profiles/imu500.yaml
rate_hz: 200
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
