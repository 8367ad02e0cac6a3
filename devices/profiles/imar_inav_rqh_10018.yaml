# iMAR iNAV-RQH-10018, the paper's reference INS (Table 5). Its data rate is not in the paper.
schema_version: 1
name: iMAR iNAV-RQH-10018 (paper Table 5)
grade: navigation
axes: [x, y, z]
gyro:
  output: rate
  arw_deg_rth: 0.0015
  bias_instability_deg_h: 0.002
accel:
  output: rate
  vrw_ug_rthz: 8
  bias_instability_ug: 10
source: "Liu, Tsai, Tsai, Chiang: An initial alignment method of INS for the static state, Table 5"
