# The six Ferraris et al. (1995) accelerometer poses: each body axis up (against gravity), then
# down. For `inswb calibrate accel LOG --plan datasets/plans/ferraris_6pose.yaml`: each rest of
# the log is matched to the pose nearest its gravity direction (within 30 deg).
schema_version: 1
poses:
  - {name: x_up, up: x}
  - {name: x_down, up: -x}
  - {name: y_up, up: y}
  - {name: y_down, up: -y}
  - {name: z_up, up: z}
  - {name: z_down, up: -z}
