#include <Eigen/Geometry>
#include <cmath>
#include <inswb/align/coarse.hpp>
#include <inswb/devices/error.hpp>
#include <stdexcept>

namespace inswb::align {

CoarseSolution coarse_align(const Eigen::Vector3d& f_ib_b, const Eigen::Vector3d& omega_ib_b,
                            const Eigen::Vector3d& down_n) {
  const double f_norm = f_ib_b.norm();
  if (!(f_norm > 0.0)) throw InsufficientDataError("coarse alignment: zero specific force (no gravity seen)");
  const Eigen::Vector3d d_b = -f_ib_b / f_norm;        // down, resolved in b
  const Eigen::Vector3d east = d_b.cross(omega_ib_b);  // Ω cos L · east
  const double e_norm = east.norm();
  if (!(e_norm > 0.0))
    throw InsufficientDataError(
        "coarse alignment: the specific force and the rate are parallel (at a pole, or no Earth rate seen)");
  const Eigen::Vector3d e_b = east / e_norm;
  const Eigen::Vector3d n_b = e_b.cross(d_b);
  CoarseSolution s;
  Eigen::Matrix3d T_b;  // the triad resolved in b, as rows
  T_b.row(0) = n_b.transpose();
  T_b.row(1) = e_b.transpose();
  T_b.row(2) = d_b.transpose();
  const Eigen::Vector3d d_n = down_n.normalized(), e_n = d_n.cross(Eigen::Vector3d::UnitX()).normalized();
  Eigen::Matrix3d T_n;  // the same triad resolved in n, as columns
  T_n << e_n.cross(d_n), e_n, d_n;
  s.C_b_n = T_n * T_b;
  s.euler_nb = euler_from_C_b_n(s.C_b_n);
  s.heading_leverage = omega_ib_b.norm() > 0.0 ? e_norm / omega_ib_b.norm() : 0.0;
  return s;
}

namespace {

// Standard deviation of angles about their circular mean, wrapped: yaw near ±180° stays continuous.
double wrapped_std(const std::vector<CoarseSample>& h, std::size_t begin) {
  double s = 0.0, c = 0.0;
  for (std::size_t i = begin; i < h.size(); ++i) {
    s += std::sin(h[i].euler_nb.yaw_rad);
    c += std::cos(h[i].euler_nb.yaw_rad);
  }
  const double mean = std::atan2(s, c);
  double v = 0.0;
  for (std::size_t i = begin; i < h.size(); ++i) {
    const double d = wrap_pi(h[i].euler_nb.yaw_rad - mean);
    v += d * d;
  }
  return std::sqrt(v / static_cast<double>(h.size() - begin));
}

}  // namespace

CoarseRun run_coarse(const ImuLog& in, const CoarseOptions& o) {
  if (!in.has_gyro() || !in.has_accel()) throw std::invalid_argument("run_coarse: needs both triads");
  if (in.gyro_signal == Signal::kCounts || in.accel_signal == Signal::kCounts)
    throw std::invalid_argument("run_coarse: calibrate raw counts first");
  ImuLog holder;
  const ImuLog& log = as_rates(in, holder);
  const double step = 1.0 / o.output_rate_hz;
  const auto window = static_cast<std::size_t>(std::llround(o.window_s * o.output_rate_hz));
  CoarseRun run;
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), w_sum = Eigen::Vector3d::Zero();
  double next = step;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const ImuSample s = log.sample(k);
    f_sum += s.accel;
    w_sum += s.gyro;
    const double t = static_cast<double>(log.t_ns[k] - log.t_ns.front()) * 1e-9;  // exact at GPS/Unix epochs
    if (t + 1e-9 < next) continue;
    next += step;
    CoarseSample cs;
    cs.t_s = t;
    const double n = static_cast<double>(k + 1);
    run.solution = coarse_align(f_sum / n, w_sum / n, o.down_n);  // cumulative means since the start
    cs.euler_nb = run.solution.euler_nb;
    run.history.push_back(cs);
    if (run.history.size() >= window)
      run.history.back().yaw_window_std_rad = wrapped_std(run.history, run.history.size() - window);
    run.stop_time_s = t;
    if (o.fixed_duration_s > 0.0) {
      if (t >= o.fixed_duration_s) return run;
    } else if (run.history.back().yaw_window_std_rad >= 0.0 &&
               run.history.back().yaw_window_std_rad < o.threshold_rad) {
      run.stopped_by_rule = true;
      return run;
    }
  }
  if (run.history.empty())
    throw InsufficientDataError("the log is shorter than one output interval of the coarse stage");
  return run;
}

}  // namespace inswb::align
