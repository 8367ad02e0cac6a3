#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/rotation_table/segmentation.hpp>

namespace inswb::rotation_table {
namespace {

constexpr double kBlock = 0.1;  // s: the resolution of the offset search
constexpr double kRadToDeg = 57.29577951308232;

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

const char* kind_name(TableSegment::Kind k) {
  switch (k) {
    case TableSegment::Kind::kStatic:
      return "static";
    case TableSegment::Kind::kRate:
      return "rate";
    case TableSegment::Kind::kTurn:
      return "turn";
  }
  return "?";
}

// Gyro means over consecutive blocks of `per_block` samples.
std::vector<Eigen::Vector3d> block_means(const ImuLog& log, std::size_t per_block) {
  std::vector<Eigen::Vector3d> means;
  for (std::size_t s = 0; s + per_block <= log.size(); s += per_block) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = s; k < s + per_block; ++k) sum += log.sample(k).gyro;
    means.push_back(sum / static_cast<double>(per_block));
  }
  return means;
}

// The output at rest before the search: the first second of the log, which must be at rest (a
// plateau is as quiet as a rest, so quietness cannot tell them apart).
Eigen::Vector3d first_rest(const std::vector<Eigen::Vector3d>& blocks, std::size_t blocks_per_s) {
  const std::size_t n = std::min(blocks.size(), std::max<std::size_t>(1, blocks_per_s));
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) m += blocks[i];
  return m / static_cast<double>(n);
}

// The block-resolution offset refined to one sample: the rate ramps fix it. A plateau's mean Earth
// rate depends on where in its turns the window lies, so 5 ms (0.5° of table angle at 100 °/s)
// left 1e-8 rad/s of misfit on noise-free data.
double refine_offset(const ImuLog& log, const Trajectory& traj, const Eigen::Vector3d& rest, double sensitivity,
                     double coarse_s, std::size_t per_block) {
  const double dt = median_dt_s(log), t0 = static_cast<double>(log.t_ns.front()) * 1e-9;
  std::vector<double> measured(log.size());
  for (std::size_t k = 0; k < log.size(); ++k) measured[k] = (log.sample(k).gyro - rest).norm() / sensitivity;
  double best = INFINITY, best_offset = coarse_s;
  const auto span = static_cast<long>(per_block);
  for (long shift = -span; shift <= span; ++shift) {
    const double offset = coarse_s + static_cast<double>(shift) * dt;
    double c = 0.0;
    for (std::size_t k = 0; k < log.size() && c < best; ++k) {
      const double t_plan = static_cast<double>(log.t_ns[k]) * 1e-9 - t0 - 0.5 * dt - offset;
      if (t_plan < 0.0 || t_plan > traj.duration_s()) continue;
      const double d = measured[k] - traj.omega_nb_b(t_plan).norm();
      c += d * d;
    }
    if (c < best) {
      best = c;
      best_offset = offset;
    }
  }
  return best_offset;
}

// What the plan says each window must show about the table axis (nominal scale; the output at
// rest, the mean of the static windows, removed).
void check_against_plan(RunSegmentation& out, const std::vector<Trajectory::Piece>& pieces,
                        const SegmentationOptions& o) {
  Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (const auto& w : out.windows) {
    if (w.kind != TableSegment::Kind::kStatic) continue;
    rest += w.gyro_mean * static_cast<double>(w.end - w.begin);
    weight += static_cast<double>(w.end - w.begin);
  }
  if (weight == 0.0) {
    out.mismatches.push_back("the plan has no static position to take the output at rest from");
    return;
  }
  rest /= weight;
  for (const auto& w : out.windows) {
    const Eigen::Vector3d rate_b = (w.gyro_mean - rest) / o.sensitivity;
    const double about_axis = rate_b.dot(pieces[static_cast<std::size_t>(w.segment)].axis_b);
    const double T = w.plan_end_s - w.plan_begin_s;
    const std::string what = fmt("segment %.0f (", static_cast<double>(w.segment)) + kind_name(w.kind) + ")";
    if (w.kind == TableSegment::Kind::kStatic && rate_b.norm() > o.rate_floor_rad_s) {
      out.mismatches.push_back(
          what + fmt(": the log turns at %.2f deg/s where the plan holds still", rate_b.norm() * kRadToDeg));
    } else if (w.kind == TableSegment::Kind::kRate &&
               std::abs(about_axis - w.rate_rad_s) > o.rate_tolerance * std::abs(w.rate_rad_s) + o.rate_floor_rad_s) {
      out.mismatches.push_back(what + fmt(": planned %.3f deg/s about the table axis, the log shows %.3f deg/s",
                                          w.rate_rad_s * kRadToDeg, about_axis * kRadToDeg));
    } else if (w.kind == TableSegment::Kind::kTurn &&
               std::abs(about_axis * T - w.angle_rad) >
                   o.rate_tolerance * std::abs(w.angle_rad) + o.rate_floor_rad_s * T) {
      out.mismatches.push_back(what + fmt(": planned %.1f deg, the log turns %.1f deg", w.angle_rad * kRadToDeg,
                                          about_axis * T * kRadToDeg));
    }
  }
}

}  // namespace

WindowKinematics window_kinematics(const TableRun& plan, double a, double b) {
  const Trajectory traj(table_motion(plan));
  WindowKinematics w;
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a) / 0.02)));
  for (int i = 0; i < steps; ++i) {
    const double s = a + (b - a) * i / steps, e = a + (b - a) * (i + 1) / steps;
    Eigen::Vector3d dth;
    Eigen::Matrix3d IC;
    traj.integrate(s, e, &dth, &IC);
    w.dtheta_nb_b += dth;
    w.int_C_n_b += IC;
  }
  return w;
}

RunSegmentation segment_run(const ImuLog& in, const TableRun& plan, const SegmentationOptions& o) {
  RunSegmentation out;
  if (!in.has_gyro()) {
    out.mismatches.push_back("the log has no gyro triad");
    return out;
  }
  ImuLog holder;
  const ImuLog& log = as_rates(in, holder);
  const Trajectory traj(table_motion(plan));
  const double dt = median_dt_s(log), plan_s = traj.duration_s();
  const auto per_block = static_cast<std::size_t>(std::max(1L, std::lround(kBlock / dt)));
  const std::vector<Eigen::Vector3d> blocks = block_means(log, per_block);
  const double block_s = static_cast<double>(per_block) * dt;
  const auto n_plan = static_cast<std::size_t>(std::ceil(plan_s / block_s));
  const double log_s = static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9;
  if (blocks.size() < n_plan) {
    out.mismatches.push_back(fmt("the log (%.1f s) is shorter than its plan (%.1f s)", log_s, plan_s));
    return out;
  }
  const Eigen::Vector3d rest0 = first_rest(blocks, static_cast<std::size_t>(std::lround(1.0 / block_s)));
  std::vector<double> measured(blocks.size()), planned(n_plan);
  for (std::size_t i = 0; i < measured.size(); ++i) measured[i] = (blocks[i] - rest0).norm() / o.sensitivity;
  for (std::size_t j = 0; j < n_plan; ++j)
    planned[j] = traj.omega_nb_b((static_cast<double>(j) + 0.5) * block_s).norm();

  double best = INFINITY;
  std::size_t best_i = 0;
  for (std::size_t i = 0; i + n_plan <= measured.size(); ++i) {
    double c = 0.0;
    for (std::size_t j = 0; j < n_plan && c < best; ++j)
      c += (measured[i + j] - planned[j]) * (measured[i + j] - planned[j]);
    if (c < best) {
      best = c;
      best_i = i;
    }
  }
  out.offset_s = refine_offset(log, traj, rest0, o.sensitivity, static_cast<double>(best_i) * block_s, per_block);
  out.profile_rms_rad_s = std::sqrt(best / static_cast<double>(n_plan));
  const double peak = *std::max_element(planned.begin(), planned.end());
  if (out.profile_rms_rad_s > 0.1 * peak + o.rate_floor_rad_s)
    out.mismatches.push_back(
        fmt("the log does not follow its plan: the best time offset (%.1f s) leaves %.2f deg/s rms between the "
            "planned and the measured rate",
            out.offset_s, out.profile_rms_rad_s * kRadToDeg));

  const double t0 = static_cast<double>(log.t_ns.front()) * 1e-9;
  const auto& pieces = traj.pieces();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const auto& p = pieces[i];
    MatchedWindow w;
    w.segment = static_cast<int>(i);
    w.kind = plan.segments[i].kind;
    w.rate_rad_s = plan.segments[i].rate_rad_s;
    w.angle_rad = plan.segments[i].angle_rad;
    if (w.kind == TableSegment::Kind::kStatic) {
      w.plan_begin_s = p.t_begin + o.guard_s;
      w.plan_end_s = p.t_end - o.guard_s;
    } else if (w.kind == TableSegment::Kind::kRate) {
      w.plan_begin_s = p.t_begin + p.t_ramp + o.guard_s;
      w.plan_end_s = p.t_begin + p.t_ramp + p.t_const - o.guard_s;
    } else {
      w.plan_begin_s = p.t_begin - o.guard_s;
      w.plan_end_s = p.t_end + o.guard_s;
    }
    if (w.plan_end_s - w.plan_begin_s < 1.0) {
      out.mismatches.push_back(
          fmt("segment %.0f is shorter than 1 s once its %.1f s guards are off", static_cast<double>(i), o.guard_s));
      continue;
    }
    const auto lo =
        std::lower_bound(log.t_ns.begin(), log.t_ns.end(),
                         static_cast<std::int64_t>(std::llround((t0 + out.offset_s + w.plan_begin_s) * 1e9)));
    const auto hi = std::upper_bound(log.t_ns.begin(), log.t_ns.end(),
                                     static_cast<std::int64_t>(std::llround((t0 + out.offset_s + w.plan_end_s) * 1e9)));
    w.begin = static_cast<std::size_t>(lo - log.t_ns.begin());
    w.end = static_cast<std::size_t>(hi - log.t_ns.begin());
    if (w.end < w.begin + 2) {
      out.mismatches.push_back(fmt("segment %.0f falls outside the log", static_cast<double>(i)));
      continue;
    }
    // The window is exactly what its samples cover, (t_begin−1, t_end−1], back in plan time: a turn
    // window's mean times its length is the turned angle only if the two lengths agree.
    const double t_first =
        w.begin > 0 ? static_cast<double>(log.t_ns[w.begin - 1]) * 1e-9 : static_cast<double>(log.t_ns[0]) * 1e-9 - dt;
    w.plan_begin_s = t_first - t0 - out.offset_s;
    w.plan_end_s = static_cast<double>(log.t_ns[w.end - 1]) * 1e-9 - t0 - out.offset_s;
    const double n = static_cast<double>(w.end - w.begin);
    Eigen::Vector3d s = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    for (std::size_t k = w.begin; k < w.end; ++k) {
      const ImuSample x = log.sample(k);
      s += x.gyro;
      s2 += x.gyro.cwiseAbs2();
      a += x.accel;
    }
    w.gyro_mean = s / n;
    w.gyro_sigma_mean = ((s2 / n - w.gyro_mean.cwiseAbs2()).cwiseMax(0.0) / n).cwiseSqrt();
    w.accel_mean = a / n;
    out.windows.push_back(w);
  }
  check_against_plan(out, pieces, o);
  return out;
}

}  // namespace inswb::rotation_table
