# A generic consumer MEMS IMU (ICM-20602 class); figures typical of the class, not of one part.
schema_version: 1
name: Generic consumer MEMS IMU
grade: consumer
rate_hz: 200
axes: [x, y, z]
gyro:
  output: rate
  range_deg_s: 2000
  arw_deg_rth: 0.2
  bias_instability_deg_h: 10
  bias_repeatability_deg_s: 1.0
accel:
  output: rate
  range_g: 16
  vrw_mps_rth: 0.2
  bias_instability_ug: 100
  bias_repeatability_mg: 30
