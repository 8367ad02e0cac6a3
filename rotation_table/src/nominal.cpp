#include <algorithm>
#include <cmath>
#include <inswb/rotation_table/segmentation.hpp>
#include <vector>

namespace inswb::rotation_table {

std::optional<GyroNominalFromRun> gyro_nominal_from_run(const ImuLog& log, const TableRun& plan) {
  if (!log.has_gyro() || log.size() < 100 || plan.segments.empty() ||
      plan.segments.front().kind != TableSegment::Kind::kStatic)
    return std::nullopt;
  double fastest = 0.0, at_fastest_s = 0.0, total_s = plan.segments.front().duration_s;
  for (const auto& s : plan.segments) {
    if (&s == &plan.segments.front()) continue;
    const double rate = std::abs(s.rate_rad_s);
    const double t = s.kind == TableSegment::Kind::kTurn ? std::abs(s.angle_rad) / std::max(rate, 1e-12) : s.duration_s;
    total_s += t;
    if (s.kind != TableSegment::Kind::kRate) continue;
    if (rate > fastest * (1.0 + 1e-9)) {
      fastest = rate;
      at_fastest_s = t;
    } else if (rate >= fastest * (1.0 - 1e-9)) {
      at_fastest_s += t;
    }
  }
  if (!(fastest > 0.0) || !(total_s > 0.0)) return std::nullopt;
  const double dt = median_dt_s(log);
  // The leading rest, less a second at its end for the table's start.
  const auto n_rest = static_cast<std::size_t>(std::max(0.0, plan.segments.front().duration_s - 1.0) / dt);
  if (n_rest < 10 || n_rest >= log.size()) return std::nullopt;
  GyroNominalFromRun r;
  for (int a = 0; a < 3; ++a) {
    double sum = 0.0;
    for (std::size_t k = 0; k < n_rest; ++k) sum += log.channel[a][k];
    r.offset[a] = sum / static_cast<double>(n_rest);
  }
  std::vector<double> mag(log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    const Eigen::Vector3d u(log.channel[0][k], log.channel[1][k], log.channel[2][k]);
    mag[k] = (u - r.offset).norm();
  }
  // The log may run longer than the plan (rest before and after): the fastest plateau still holds
  // at least this share of it, and the quantile at half that share lies well inside the plateau.
  const double log_s = static_cast<double>(log.size()) * dt;
  const double share = std::min(1.0, at_fastest_s / std::max(log_s, total_s));
  const auto k = static_cast<std::size_t>((1.0 - 0.5 * share) * static_cast<double>(mag.size() - 1));
  std::nth_element(mag.begin(), mag.begin() + static_cast<std::ptrdiff_t>(k), mag.end());
  if (!(mag[k] > 0.0)) return std::nullopt;
  r.sensitivity = mag[k] / fastest;
  return r;
}

}  // namespace inswb::rotation_table
