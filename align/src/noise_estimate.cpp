#include <inswb/align/noise_estimate.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace inswb::align {
namespace {

double robust_sigma(std::vector<double> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double median = *mid;
  for (double& x : v) x = std::abs(x - median);
  std::nth_element(v.begin(), mid, v.end());
  return 1.4826 * *mid;  // MAD -> σ for a Gaussian
}

}  // namespace

LogNoise white_noise_from_log(const ImuLog& log) {
  if (log.size() < 100 || !log.has_gyro() || !log.has_accel())
    throw InsufficientDataError("the white noise cannot be estimated from fewer than 100 samples of all six channels");
  if (log.gyro_signal != Signal::kRate || log.accel_signal != Signal::kRate)
    throw std::invalid_argument("white_noise_from_log: needs rates in SI");
  const double dt = median_dt_s(log);
  LogNoise n;
  std::vector<double> d(log.size() - 1);
  for (int c = 0; c < kChannelCount; ++c) {
    const auto& v = log.channel[c];
    for (std::size_t k = 1; k < v.size(); ++k) d[k - 1] = v[k] - v[k - 1];
    // Var(u_k − u_{k−1}) = 2 σ² for white noise of σ² = N²/Δt per sample.
    const double density = robust_sigma(d) / std::sqrt(2.0) * std::sqrt(dt);
    (c < 3 ? n.gyro_white : n.accel_white)[c % 3] = density;
  }
  return n;
}

GradeBias grade_bias(const std::string& grade) {
  using units::deg_h_to_rad_s;
  const double ug = units::kStandardGravity * 1e-6;
  if (grade == "navigation") return {deg_h_to_rad_s(0.01), 100.0 * ug};
  if (grade == "tactical") return {deg_h_to_rad_s(10.0), 3000.0 * ug};
  if (grade == "industrial") return {deg_h_to_rad_s(100.0), 10000.0 * ug};
  if (grade == "consumer") return {deg_h_to_rad_s(1000.0), 30000.0 * ug};
  throw std::invalid_argument("grade_bias: unknown grade '" + grade + "'");
}

}  // namespace inswb::align
