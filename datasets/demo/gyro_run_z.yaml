# Demo session, stage 1: EVO-20M run with body z along the table axis (plan: evo20m_plan.yaml).
schema_version: 1
description: "demo, EVO-20M gyro run, z along the table axis"
seed: 102
profile: ../../devices/profiles/imu500.yaml
rate_hz: 200
site: {lat_deg: 23.0293, lon_deg: 120.2203, h_m: 30.0}
output: {format: bin, file: gyro_run_z.bin}
motion:
  kind: table
  zero_azimuth_deg: 0
  accel_deg_s2: 100
  mounting: {up: -z, toward_zero: x}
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
