#include <algorithm>
#include <cmath>
#include <inswb/align/noise_estimate.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/parallel.hpp>
#include <inswb/devices/rank_select.hpp>
#include <inswb/devices/units.hpp>
#include <stdexcept>
#include <vector>

namespace inswb::align {
namespace {

// 1.4826 × the median absolute deviation of value(0..n−1): σ for a Gaussian. The values are
// selected as they are computed, with no copy of them.
template <class ValueOf>
double robust_sigma(std::size_t n, const ValueOf& value) {
  const double median = median_of(n, value);
  return 1.4826 * median_of(n, [&](std::size_t k) { return std::abs(value(k) - median); });
}

}  // namespace

LogNoise white_noise_from_log(const ImuLog& log) {
  if (log.size() < 100 || !log.has_gyro() || !log.has_accel())
    throw InsufficientDataError("the white noise cannot be estimated from fewer than 100 samples of all six channels");
  if (log.gyro_signal != Signal::kRate || log.accel_signal != Signal::kRate)
    throw std::invalid_argument("white_noise_from_log: needs rates in SI");
  const double dt = median_dt_s(log);
  LogNoise n;
  parallel_for(kChannelCount, hardware_threads(), [&](std::size_t c, int) {  // no scratch: the channels side by side
    const auto& v = log.channel[c];
    // Var(u_k − u_{k−1}) = 2 σ² for white noise of σ² = N²/Δt per sample.
    const double density =
        robust_sigma(v.size() - 1, [&v](std::size_t k) { return v[k + 1] - v[k]; }) / std::sqrt(2.0) * std::sqrt(dt);
    (c < 3 ? n.gyro_white : n.accel_white)[c % 3] = density;
  });
  return n;
}

}  // namespace inswb::align
