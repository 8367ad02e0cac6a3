# IMU500, the tactical-grade IMU of the alignment paper (Liu et al., section 2.1, Table 1).
schema_version: 1
name: IMU500 (paper Table 1)
grade: tactical
rate_hz: 600
axes: [x, y, z]            # the sensor axes are body forward-right-down
gyro:
  output: rate
  arw_deg_rth: 0.007
  bias_instability_deg_h: 0.3
accel:
  output: rate
  vrw_mps_rth: 0.0288
  bias_instability_ug: 20
source: "Liu, Tsai, Tsai, Chiang: An initial alignment method of INS for the static state, Table 1"
