# IMU500 in a parked car with the engine idling (25 Hz firing frequency and harmonics) and
# occasional impulsive outliers: the paper's alignment conditions (section 2.3).
schema_version: 1
description: IMU500 in a vehicle, engine running, 300 s
seed: 41
profile: ../../devices/profiles/imu500.yaml
site: {lat_deg: 23.0293, lon_deg: 120.2203, h_m: 30.0}
output: {format: kfgins, file: vehicle_engine_on.txt}
motion:
  kind: static
  duration_s: 300
  attitude_deg: {roll: 0.8, pitch: 2.1, yaw: -178.5}
vibration:
  fundamental_hz: 25
  harmonics: [1.0, 0.4, 0.15]
  gyro_deg_s: [0.02, 0.03, 0.01]
  accel_mps2: [0.05, 0.04, 0.15]
outliers: {probability: 2e-5, gyro_deg_s: 2.0, accel_mps2: 3.0}
