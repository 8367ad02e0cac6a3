# The 6-DOF MEMS IMU of the imucal sessions in shared/data/calib/imucal (raw counts:
# 2048 LSB/g, 16.384 LSB/(deg/s), i.e. +-16 g and +-2000 deg/s ranges of a 16-bit ADC).
schema_version: 1
name: imucal example MEMS IMU (raw counts)
grade: consumer
rate_hz: 204.8
axes: [x, y, z]
gyro:
  output: counts
  sensitivity_counts_per_deg_s: 16.384
  range_deg_s: 2000
  bias_repeatability_deg_s: 3
accel:
  output: counts
  sensitivity_counts_per_g: 2048
  range_g: 16
  bias_repeatability_mg: 30
