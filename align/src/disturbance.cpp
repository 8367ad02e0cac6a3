#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/align/disturbance.hpp>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

namespace inswb::align {
namespace {

// RMS over axes of the spread of 1 s means about their overall mean (one triad).
double spread_of_means(const std::array<std::vector<double>, kChannelCount>& all, int first) {
  double total = 0.0;
  for (int a = first; a < first + 3; ++a) {
    const std::vector<double>& means = all[a];
    double m = 0.0;
    for (double v : means) m += v;
    m /= static_cast<double>(means.size());
    double v2 = 0.0;
    for (double v : means) v2 += (v - m) * (v - m);
    total += v2 / static_cast<double>(means.size() - 1);
  }
  return std::sqrt(total / 3.0);
}

// The largest angle between a 1 s mean of f and the overall mean direction, and its second.
std::pair<double, double> tilt_wander(const std::array<std::vector<double>, kChannelCount>& all) {
  const std::size_t n = all[3].size();
  double sum[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < 3; ++a)
    for (double v : all[3 + a]) sum[a] += v;
  const double norm = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
  std::pair<double, double> worst{0.0, 0.0};
  if (!(norm > 0.0)) return worst;
  for (std::size_t k = 0; k < n; ++k) {
    const double f[3] = {all[3][k], all[4][k], all[5][k]};
    const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    const double c = (f[0] * sum[0] + f[1] * sum[1] + f[2] * sum[2]) / (fn * norm);
    const double angle = std::acos(std::clamp(c, -1.0, 1.0));
    if (angle > worst.first) worst = {angle, static_cast<double>(k) + 0.5};
  }
  return worst;
}

}  // namespace

DisturbanceReport detect_disturbance(const ImuLog& in, const DisturbanceOptions& o) {
  if (!in.has_gyro() || !in.has_accel()) throw std::invalid_argument("detect_disturbance: needs both triads");
  ImuLog holder;
  const ImuLog& log = as_rates(in, holder);
  const auto per_second = static_cast<std::size_t>(std::llround(1.0 / median_dt_s(log)));
  std::array<std::vector<double>, kChannelCount> means;
  for (int c = 0; c < kChannelCount; ++c) {
    const std::vector<double>& y = log.channel[c];
    means[c] = second_means(y.size(), per_second, [&y](std::size_t k) { return y[k]; });
  }
  return judge_disturbance(means, o);
}

DisturbanceReport judge_disturbance(const std::array<std::vector<double>, kChannelCount>& means,
                                    const DisturbanceOptions& o) {
  if (!(o.gyro_arw > 0.0) && !(o.accel_vrw > 0.0)) throw std::invalid_argument("detect_disturbance: needs ARW or VRW");
  for (const auto& m : means)
    if (m.size() < 10) throw std::invalid_argument("detect_disturbance: needs at least 10 s");
  DisturbanceReport r;
  if (o.gyro_arw > 0.0) r.gyro_ratio = spread_of_means(means, 0) / o.gyro_arw;  // ARW/√(1 s) = ARW numerically
  if (o.accel_vrw > 0.0) r.accel_ratio = spread_of_means(means, 3) / o.accel_vrw;
  r.disturbed = r.gyro_ratio > o.factor || r.accel_ratio > o.factor;
  std::tie(r.tilt_wander_rad, r.tilt_wander_at_s) = tilt_wander(means);
  char buf[256];
  std::snprintf(
      buf, sizeof buf, "1 s means spread %.3g x the gyro noise, %.3g x the accelerometer noise: %s", r.gyro_ratio,
      r.accel_ratio,
      r.disturbed ? "disturbed base (inertial-frame coarse alignment)" : "quiet base (analytic coarse alignment)");
  r.summary = buf;
  return r;
}

}  // namespace inswb::align
