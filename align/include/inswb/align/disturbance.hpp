#pragma once
// Is the base disturbed? One-second means of the rates average white noise and quantization away,
// leaving the sensor's σ = ARW/√1 s (VRW/√1 s for f); sway, people moving and an idling engine do
// not average away at that scale. The ratio of the observed spread of the one-second means to that
// expectation decides between the analytic coarse alignment (quiet base) and the inertial-frame
// one (disturbed base).
#include <array>
#include <inswb/devices/imu_log.hpp>
#include <string>
#include <vector>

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
  /// The largest angle between a 1 s mean of f and the mean over the log [rad], and the time of
  /// that second from the start: how far the base's attitude wanders (sway: tenths of a degree; a
  /// unit turned by hand: tens of degrees).
  double tilt_wander_rad = 0.0;
  double tilt_wander_at_s = 0.0;
  std::string summary;  // one line for the user
};

/// Needs both triads (rates or increments) and at least 10 s; throws std::invalid_argument
/// otherwise, or when neither noise density is given.
DisturbanceReport detect_disturbance(const ImuLog& log, const DisturbanceOptions& options);

/// Means of consecutive blocks of `per_second` values read by value(k), k < n (a last partial
/// block dropped): the input of the judgement, taken one channel at a time.
template <class ValueOf>
std::vector<double> second_means(std::size_t n, std::size_t per_second, ValueOf&& value) {
  std::vector<double> means;
  for (std::size_t b = 0; b + per_second <= n; b += per_second) {
    double s = 0.0;
    for (std::size_t k = b; k < b + per_second; ++k) s += value(k);
    means.push_back(s / static_cast<double>(per_second));
  }
  return means;
}

/// The judgement from the one-second means of the six channels (gx..az): for a caller that
/// prepares the channels one at a time instead of holding a second copy of the log. Throws
/// std::invalid_argument for fewer than 10 means or when neither noise density is given.
DisturbanceReport judge_disturbance(const std::array<std::vector<double>, kChannelCount>& means,
                                    const DisturbanceOptions& options);

}  // namespace inswb::align
