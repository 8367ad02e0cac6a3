# One EVO-20M run: IMU500 with its y axis up, table zero mark due north;
# static, +-10 and +-100 deg/s plateaus, and two +-720 deg position turns.
schema_version: 1
description: EVO-20M gyro calibration run, y axis along the table axis
seed: 23
profile: ../../devices/profiles/imu500.yaml
site: {lat_deg: 23.0293, lon_deg: 120.2203, h_m: 30.0}
output: {format: bin, file: evo20m_run_y.bin}
motion:
  kind: table
  zero_azimuth_deg: 0
  accel_deg_s2: 100
  mounting: {up: y, toward_zero: z}
  segments:
    - {static_s: 30}
    - {rate_deg_s: 10, hold_s: 30}
    - {static_s: 10}
    - {rate_deg_s: -10, hold_s: 30}
    - {static_s: 10}
    - {rate_deg_s: 100, hold_s: 30}
    - {static_s: 10}
    - {rate_deg_s: -100, hold_s: 30}
    - {static_s: 10}
    - {turn_deg: 720, rate_deg_s: 20}
    - {static_s: 10}
    - {turn_deg: -720, rate_deg_s: 20}
    - {static_s: 30}
errors:
  gyro:
    bias_deg_h: [2.0, -1.5, 0.7]
    scale_factor_ppm: [300, -200, 150]
    misalignment_arcsec: [[0, 20, -15], [10, 0, 30], [-25, 5, 0]]
