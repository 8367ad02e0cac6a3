# The demo's EVO-20M gyro session (gyro_run_{z,x,y}.yaml) as a calibration
# plan (docs/table.md "Plan"): three runs, each body axis along the vertical table axis in turn.
# The table's zero azimuth is left out, so `inswb calibrate gyro` fits it from the Earth rate.
schema_version: 1
accel_deg_s2: 100
runs:
  - name: z_down
    log: gyro_run_z.bin
    mounting: {up: -z, toward_zero: x}
    segments:
      - {static_s: 25}          # the logs hold still 5 s longer before the table starts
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
  - name: x_up
    log: gyro_run_x.bin
    mounting: {up: x, toward_zero: y}
    segments:
      - {static_s: 25}          # the logs hold still 5 s longer before the table starts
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
  - name: y_up
    log: gyro_run_y.bin
    mounting: {up: y, toward_zero: z}
    segments:
      - {static_s: 25}          # the logs hold still 5 s longer before the table starts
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
