# The navigation-grade ring-laser-gyro IMU of shared/data/align/psins_lasergyro.imu (PSINS SIMU
# text, 100 Hz). Sensor axes are x-Right, y-Forward, z-Up: body FRD = (y, x, -z).
schema_version: 1
name: PSINS laser-gyro strapdown IMU (lasergyro.imu)
grade: navigation
rate_hz: 100
axes: [y, x, -z]
gyro:
  output: increment
  arw_deg_rth: 0.002          # navigation grade, assumed (not published with the data)
  bias_instability_deg_h: 0.005
  bias_repeatability_deg_h: 0.01
accel:
  output: increment
  vrw_ug_rthz: 20
  bias_instability_ug: 20
