# InvenSense MPU-9150 as logged in shared/data/calib/mikoff_mpu9150 (100 Hz, m/s^2 and rad/s,
# no time column). Spec-sheet figures from the MPU-9150 product specification (typical values).
schema_version: 1
name: InvenSense MPU-9150 (mikoff/imu-calib logs)
grade: consumer
rate_hz: 100
axes: [x, y, z]
gyro:
  output: rate
  range_deg_s: 2000
  arw_deg_rth: 0.3               # 0.005 deg/s/rtHz noise density
  bias_repeatability_deg_s: 7    # +-20 deg/s initial ZRO tolerance taken as 3 sigma
accel:
  output: rate
  range_g: 2
  vrw_ug_rthz: 400
  bias_repeatability_mg: 27      # +-80 mg initial tolerance taken as 3 sigma
