#include <algorithm>
#include <cmath>
#include <inswb/calib/static_detection.hpp>
#include <inswb/devices/error.hpp>
#include <stdexcept>

namespace inswb::calib {
namespace {

// Sum over the axes of the variance in a centred window, from prefix sums of y and y² (long double).
std::vector<double> window_variance(const ImuLog& log, std::size_t half) {
  const std::size_t n = log.size();
  std::vector<double> var(n, 0.0);
  for (int a = 3; a < 6; ++a) {
    const auto& y = log.channel[a];
    std::vector<long double> s(n + 1, 0.0L), s2(n + 1, 0.0L);
    const long double y0 = y[0];
    for (std::size_t k = 0; k < n; ++k) {
      const long double v = y[k] - y0;
      s[k + 1] = s[k] + v;
      s2[k + 1] = s2[k] + v * v;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t b = k > half ? k - half : 0, e = std::min(n, k + half + 1);
      const long double m = static_cast<long double>(e - b);
      const long double mean = (s[e] - s[b]) / m;
      var[k] += static_cast<double>(std::max(0.0L, (s2[e] - s2[b]) / m - mean * mean));
    }
  }
  return var;
}

StaticInterval summarize(const ImuLog& log, std::size_t b, std::size_t e) {
  StaticInterval iv;
  iv.begin = b;
  iv.end = e;
  iv.t_begin_s = static_cast<double>(log.t_ns[b] - log.t_ns.front()) * 1e-9;
  iv.t_end_s = static_cast<double>(log.t_ns[e - 1] - log.t_ns.front()) * 1e-9;
  const double n = static_cast<double>(e - b);
  for (int a = 0; a < 3; ++a) {
    long double s = 0.0L, s2 = 0.0L;
    const auto& y = log.channel[3 + a];
    for (std::size_t k = b; k < e; ++k) s += y[k];
    const long double mean = s / n;
    for (std::size_t k = b; k < e; ++k) s2 += (y[k] - mean) * (y[k] - mean);
    iv.accel_mean[a] = static_cast<double>(mean);
    iv.accel_std[a] = static_cast<double>(std::sqrt(s2 / n));
    if (log.has_gyro()) {
      long double g = 0.0L;
      for (std::size_t k = b; k < e; ++k) g += log.channel[a][k];
      iv.gyro_mean[a] = static_cast<double>(g / n);
    }
  }
  return iv;
}

}  // namespace

StaticDetection detect_static(const ImuLog& log, double factor, const StaticDetectionOptions& o) {
  if (!log.has_accel()) throw std::invalid_argument("detect_static: needs the three accelerometer channels");
  if (log.size() < 10)
    throw InsufficientDataError(log.source + ": " + std::to_string(log.size()) +
                                " samples: too few to find static poses");
  if (log.accel_signal == Signal::kIncrement)
    throw std::invalid_argument("detect_static: give accelerometer rates, not increments");
  const double dt = median_dt_s(log);
  const auto half = static_cast<std::size_t>(std::max(2.0, std::round(0.5 * o.window_s / dt)));
  const std::vector<double> var = window_variance(log, half);
  std::vector<double> sorted = var;
  const auto decile = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 10);
  std::nth_element(sorted.begin(), decile, sorted.end());
  StaticDetection d;
  d.threshold_factor = factor;
  // Noise-free data rest at zero variance, and the prefix sums round at ~1e-13 of the signal
  // squared: the floor, a spread of 1e-6 of the signal (1 µg, below any accelerometer's noise),
  // keeps the threshold above that rounding.
  double level2 = 0.0;
  for (int a = 3; a < 6; ++a) level2 += log.channel[a][log.size() / 2] * log.channel[a][log.size() / 2];
  d.base_variance = std::max(*decile, 1e-12 * std::max(level2, 1e-30));
  const double threshold = factor * d.base_variance;
  const auto min_len = static_cast<std::size_t>(o.min_duration_s / dt);
  const auto guard = static_cast<std::size_t>(o.guard_s / dt);
  for (std::size_t k = 0; k < var.size();) {
    if (var[k] > threshold) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < var.size() && var[e] <= threshold) ++e;
    // The window sees motion half a window before it starts: the guard covers that too.
    const std::size_t b = k == 0 ? 0 : k + guard, stop = e == var.size() ? e : (e > guard ? e - guard : k);
    if (stop > b && stop - b >= min_len) d.intervals.push_back(summarize(log, b, stop));
    k = e;
  }
  return d;
}

Validation validate(const StaticDetectionOptions& o) {
  if (o.threshold_factor)
    if (auto p = check_range("threshold_factor", *o.threshold_factor, 1.0, 1e6)) return p;
  if (auto p = check_range("window_s", o.window_s, 0.0, 1e4)) return p;
  if (auto p = check_range("min_duration_s", o.min_duration_s, 0.0, 1e5)) return p;
  return check_range("guard_s", o.guard_s, 0.0, 1e4, true);
}

}  // namespace inswb::calib
