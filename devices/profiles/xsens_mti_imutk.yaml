# Xsens MTi as logged in shared/data/calib/imu_tk_xsens: raw 16-bit ADC counts, mid-scale 32768,
# about 415 counts per m/s^2 and 4770 counts per rad/s (the data README), 100 Hz.
schema_version: 1
name: Xsens MTi (imu_tk test data, raw counts)
grade: industrial
rate_hz: 100
axes: [x, y, z]
gyro:
  output: counts
  sensitivity_counts_per_rad_s: 4770
  offset_counts: [32768, 32768, 32768]
  # No zero-rate tolerance is published for these raw channels; the log's rest offsets from
  # mid-scale reach 340 counts (4 deg/s), so 3 deg/s (1 sigma) is taken.
  bias_repeatability_deg_s: 3.0
accel:
  output: counts
  sensitivity_counts_per_mps2: 415
  offset_counts: [32768, 32768, 32768]
