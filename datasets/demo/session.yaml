# The bundled demo as one lab session (docs/sessions.md): one simulated IMU500 taken through the
# three stages. `inswb demo` runs it; `inswb run datasets/demo/session.yaml -o DIR` does the same.
# Logs given as `{scenario: FILE}` are simulated into DIR/sim/<scenario>/ first.
schema_version: 1
description: IMU500 demo unit, simulated (datasets/demo/README.md)
unit: {serial: DEMO-001, name: "IMU500 (simulated)", profile: ../../devices/profiles/imu500.yaml}
site: {lat_deg: 23.0293, lon_deg: 120.2203, height_m: 30}
operator: demo
date: 2026-12-16
stages:
  accel:
    log: {scenario: accel_12pos.yaml}
  gyro:
    plan: evo20m_plan.yaml
    logs: [{scenario: gyro_run_z.yaml}, {scenario: gyro_run_x.yaml}, {scenario: gyro_run_y.yaml}]
  allan:
    log: {scenario: allan_static.yaml}
  align:
    log: {scenario: imu500_static.yaml}
    reference: demo_reference.csv     # the simulated attitude (roll 1.5, pitch -0.8, yaw 75 deg)
  export:                             # the noise model for the next tool (docs/exports.md)
    - {to: openvins}                  # DIR/kalibr_imu_chain.yaml, with the calibrations' intrinsics
    - {to: kfgins}                    # DIR/kfgins_imu.yaml
