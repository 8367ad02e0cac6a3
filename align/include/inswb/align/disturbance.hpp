#pragma once
// Is the base disturbed? One-second means of the rates average white noise and quantization away,
// leaving the sensor's σ = ARW/√1 s (VRW/√1 s for f); sway, people moving and an idling engine do
// not average away at that scale. The ratio of the observed spread of the one-second means to that
// expectation decides between the analytic coarse alignment (quiet base) and the inertial-frame
// one (disturbed base).
#include <string>

#include <inswb/devices/imu_log.hpp>

namespace inswb::align {

struct DisturbanceOptions {
  double gyro_arw = 0.0;   // [rad/s/√Hz] from the profile or noise.json; 0: not judged on gyros
  double accel_vrw = 0.0;  // [m/s²/√Hz]; 0: not judged on accelerometers
  double factor = 5.0;     // disturbed when the spread exceeds factor × the expectation
};

struct DisturbanceReport {
  bool disturbed = false;
  double gyro_ratio = 0.0;   // spread of the 1 s gyro means / (ARW/√1 s)
  double accel_ratio = 0.0;  // the same for f
  std::string summary;       // one line for the user
};

/// Needs both triads (rates or increments) and at least 10 s; throws std::invalid_argument
/// otherwise, or when neither noise density is given.
DisturbanceReport detect_disturbance(const ImuLog& log, const DisturbanceOptions& options);

}  // namespace inswb::align
