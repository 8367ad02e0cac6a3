#pragma once
// Static intervals of a multi-position session (docs/calibration.md): the accelerometer variance
// over a sliding window is compared with a threshold; runs of rest longer than a minimum, shrunk
// by guard bands next to motion, are the poses.
#include <Eigen/Core>
#include <inswb/devices/imu_log.hpp>
#include <inswb/devices/options.hpp>
#include <optional>
#include <vector>

namespace inswb::calib {

/// The threshold when neither the user nor a search gives one: 8 × the quietest decile's window
/// variance (docs/calibration.md "Static detection").
inline constexpr double kDefaultThresholdFactor = 8.0;

struct StaticDetectionOptions {
  double window_s = 1.0;        // sliding variance window
  double min_duration_s = 3.0;  // shorter rests are not poses
  double guard_s = 0.5;         // trimmed at both ends of a rest, next to motion
  /// Threshold on the window variance, as a multiple of the quietest decile's; absent: chosen
  /// by the calibration that uses the intervals (calibrate_accel_auto).
  std::optional<double> threshold_factor;
  double threshold_or_default() const { return threshold_factor.value_or(kDefaultThresholdFactor); }
};
/// The first invalid field (threshold_factor in (1, 1e6], min_duration_s in (0, 1e5], ...).
Validation validate(const StaticDetectionOptions& options);

struct StaticInterval {
  std::size_t begin = 0, end = 0;                        // sample indices [begin, end)
  double t_begin_s = 0.0, t_end_s = 0.0;                 // seconds from the first sample
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();  // log units (SI or counts)
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_std = Eigen::Vector3d::Zero();  // per-sample spread
};

struct StaticDetection {
  std::vector<StaticInterval> intervals;
  double threshold_factor = 0.0;
  double base_variance = 0.0;  // the quietest decile's window variance
};

/// Needs the three accelerometer channels as rates (or counts); throws std::invalid_argument otherwise.
StaticDetection detect_static(const ImuLog& log, double threshold_factor, const StaticDetectionOptions& options);

}  // namespace inswb::calib
