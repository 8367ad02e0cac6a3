#include <inswb/align/disturbance.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace inswb::align {
namespace {

// RMS over axes of the spread of 1 s means about their overall mean (one triad).
double spread_of_means(const ImuLog& log, int first, std::size_t per_second) {
  double total = 0.0;
  for (int a = first; a < first + 3; ++a) {
    const auto& y = log.channel[a];
    std::vector<double> means;
    for (std::size_t b = 0; b + per_second <= y.size(); b += per_second) {
      double s = 0.0;
      for (std::size_t k = b; k < b + per_second; ++k) s += y[k];
      means.push_back(s / static_cast<double>(per_second));
    }
    double m = 0.0;
    for (double v : means) m += v;
    m /= static_cast<double>(means.size());
    double v2 = 0.0;
    for (double v : means) v2 += (v - m) * (v - m);
    total += v2 / static_cast<double>(means.size() - 1);
  }
  return std::sqrt(total / 3.0);
}

}  // namespace

DisturbanceReport detect_disturbance(const ImuLog& in, const DisturbanceOptions& o) {
  if (!in.has_gyro() || !in.has_accel()) throw std::invalid_argument("detect_disturbance: needs both triads");
  if (!(o.gyro_arw > 0.0) && !(o.accel_vrw > 0.0)) throw std::invalid_argument("detect_disturbance: needs ARW or VRW");
  const ImuLog log = to_rates(in);
  const double dt = median_dt_s(log);
  const auto per_second = static_cast<std::size_t>(std::llround(1.0 / dt));
  if (log.size() < 10 * per_second) throw std::invalid_argument("detect_disturbance: needs at least 10 s");
  DisturbanceReport r;
  if (o.gyro_arw > 0.0) r.gyro_ratio = spread_of_means(log, 0, per_second) / o.gyro_arw;     // ARW/√(1 s) = ARW numerically
  if (o.accel_vrw > 0.0) r.accel_ratio = spread_of_means(log, 3, per_second) / o.accel_vrw;
  r.disturbed = r.gyro_ratio > o.factor || r.accel_ratio > o.factor;
  char buf[256];
  std::snprintf(buf, sizeof buf, "1 s means spread %.3g x the gyro noise, %.3g x the accelerometer noise: %s", r.gyro_ratio, r.accel_ratio,
                r.disturbed ? "disturbed base (inertial-frame coarse alignment)" : "quiet base (analytic coarse alignment)");
  r.summary = buf;
  return r;
}

}  // namespace inswb::align
