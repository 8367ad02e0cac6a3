#pragma once
// Sensor noise figures when nothing better is known: the white noise of a static log estimated
// from the log itself (docs/alignment.md "Inputs"); the typical biases of a grade are in
// inswb/devices/grade.hpp.
#include <Eigen/Core>
#include <inswb/devices/imu_log.hpp>
#include <string>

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

}  // namespace inswb::align
