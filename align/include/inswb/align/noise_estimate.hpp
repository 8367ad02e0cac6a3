#pragma once
// Sensor noise figures when nothing better is known: the white noise of a static log estimated
// from the log itself, and the typical turn-on bias of a sensor grade (docs/alignment.md "Inputs").
#include <Eigen/Core>
#include <string>

#include <inswb/devices/imu_log.hpp>

namespace inswb::align {

/// White-noise density of each axis [rad/s/√Hz or m/s²/√Hz] from the first differences of a
/// static log of rates: N = σ(Δu)/√2 · √Δt, σ robust (1.4826 · MAD). Differencing removes the
/// bias and slow drift; vibration and quantization only raise N, so the figure errs on the
/// conservative side. Needs ≥ 100 samples of a complete triad; InsufficientDataError otherwise.
struct LogNoise {
  Eigen::Vector3d gyro_white = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_white = Eigen::Vector3d::Zero();
};
LogNoise white_noise_from_log(const ImuLog& log);

/// Typical 1σ turn-on bias of a grade, the upper half of the ranges in Groves, "Principles of GNSS,
/// Inertial, and Multisensor Integrated Navigation Systems", 2nd ed., §4.4 (navigation ≈ aviation
/// grade, industrial between tactical and automotive, consumer ≈ automotive/MEMS).
struct GradeBias {
  double gyro_rad_s = 0.0;
  double accel_mps2 = 0.0;
};
/// "navigation", "tactical", "industrial" or "consumer"; std::invalid_argument otherwise.
GradeBias grade_bias(const std::string& grade);

}  // namespace inswb::align
