#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/calib/gyro_poses.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

#include "conditioning.hpp"
#include "fit_covariance.hpp"
#include "solver_options.hpp"

namespace inswb::calib {
namespace {

// The motions fit S and M (p: s_x s_y s_z, then M(0,1) M(0,2) M(1,0) M(1,2) M(2,0) M(2,1)); the
// bias comes from the initial rest alone.
constexpr int kPoseParams = kGyroParams - kGyroScale;

// One motion: integrate ω_nb = ((I + S)(I + M))⁻¹ (u − b)/N − Ω sin L · up (the Earth rate's
// vertical part, up carried along as the body turns; the horizontal part is unknown without a
// heading and left out) sample by sample, and compare Rᵀ g_from with g_to, unit vectors in b.
struct MotionResidual {
  std::vector<Eigen::Vector3d> u;  // (u − b)/N [rad/s]
  std::vector<double> dt;
  Eigen::Vector3d g_from, g_to;
  double earth_up = 0.0;  // Ω sin L [rad/s]
  double inv_sigma = 1.0;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    Eigen::Matrix<T, 3, 3> A;
    A << T(1.0), p[3], p[4], p[5], T(1.0), p[6], p[7], p[8], T(1.0);
    const Eigen::Matrix<T, 3, 3> F =
        Eigen::Matrix<T, 3, 1>(T(1.0) + p[0], T(1.0) + p[1], T(1.0) + p[2]).asDiagonal() * A;
    const Eigen::Matrix<T, 3, 3> K = F.inverse();
    T q[4] = {T(1.0), T(0.0), T(0.0), T(0.0)};
    for (std::size_t k = 0; k < u.size(); ++k) {
      const T qc[4] = {q[0], -q[1], -q[2], -q[3]};
      const T up0[3] = {T(g_from.x()), T(g_from.y()), T(g_from.z())};
      T up[3];
      ceres::UnitQuaternionRotatePoint(qc, up0, up);  // the start's up, in the body at k
      const Eigen::Matrix<T, 3, 1> th =
          (K * u[k].cast<T>() - T(earth_up) * Eigen::Matrix<T, 3, 1>(up[0], up[1], up[2])) * T(dt[k]);
      T dq[4], qn[4];
      ceres::AngleAxisToQuaternion(th.data(), dq);
      ceres::QuaternionProduct(q, dq, qn);  // body at k relative to the body at the start
      for (int i = 0; i < 4; ++i) q[i] = qn[i];
    }
    T R[9];
    ceres::QuaternionToRotation(q, R);  // row-major: v_from = R v_to
    for (int i = 0; i < 3; ++i) {
      const T pred =
          R[0 * 3 + i] * T(g_from.x()) + R[1 * 3 + i] * T(g_from.y()) + R[2 * 3 + i] * T(g_from.z());  // Rᵀ g_from
      r[i] = (T(g_to[i]) - pred) * T(inv_sigma);
    }
    return true;
  }
};

Eigen::Vector3d gravity_direction(const StaticInterval& iv, const TriadModel& accel) {
  return correct(accel, iv.accel_mean).normalized();
}

double direction_sigma(const StaticInterval& iv, const TriadModel& accel) {
  const double n = static_cast<double>(std::max<std::size_t>(1, iv.end - iv.begin));
  const Eigen::Vector3d f = correct(accel, iv.accel_mean);
  const double s = (accel.correction_matrix() * iv.accel_std).norm() / std::sqrt(3.0 * n);
  return std::max(s / f.norm(), 1e-9);
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// At least six poses, and a first rest long enough for the bias; false (and the status set) if not.
bool check_session(const std::vector<StaticInterval>& poses, const GyroPosesOptions& o, GyroPoseCalibration& out) {
  if (poses.size() < 6) {
    out.status = {SolveStatus::Code::kInsufficientData,
                  std::to_string(poses.size()) + " static poses: at least 6 (12 or more recommended) are needed"};
    return false;
  }
  out.initial_rest_s = poses.front().t_end_s - poses.front().t_begin_s;
  if (out.initial_rest_s < o.min_initial_rest_s) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the first rest lasts %.1f s: the gyro bias needs at least %.1f s of rest at the start",
                  out.initial_rest_s, o.min_initial_rest_s);
    out.status = {SolveStatus::Code::kInsufficientData, buf};
    return false;
  }
  return true;
}

// ---- Build: the bias from the initial rest, and every motion between two poses as a residual.

// What the initial rest gives: the bias, the gravity direction and the per-sample noise.
struct RestEstimate {
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();  // output units
  Eigen::Vector3d up_b = Eigen::Vector3d::Zero();       // unit, from the calibrated accelerometers
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();       // output units
  double earth_up_rad_s = 0.0;                          // Ω sin L, taken out of the bias
  double gyro_var = 0.0;                                // per-sample rate noise, mean of the axes [output units²]
  double n_samples = 0.0;
};

double rest_rate_variance(const ImuLog& log, const StaticInterval& rest) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
  for (std::size_t k = rest.begin; k < rest.end; ++k) {
    s += log.sample(k).gyro;
    s2 += log.sample(k).gyro.cwiseAbs2();
  }
  const double n = static_cast<double>(rest.end - rest.begin);
  return (s2 / n - (s / n).cwiseAbs2()).cwiseMax(0.0).sum() / 3.0;
}

// Bias from the initial rest, less the Earth rate's vertical part (known from the accelerometers;
// its horizontal part, at most Ω cos L, stays unknown and goes into the bias σ).
RestEstimate rest_estimate(const ImuLog& log, const StaticInterval& rest, const GyroPosesOptions& o) {
  RestEstimate r;
  r.gyro_mean = rest.gyro_mean;
  r.up_b = gravity_direction(rest, o.accel);
  r.earth_up_rad_s = earth_rate_rad_s() * std::sin(o.lat_rad);
  r.bias = rest.gyro_mean - o.sensitivity * r.earth_up_rad_s * r.up_b;
  r.gyro_var = rest_rate_variance(log, rest);
  r.n_samples = static_cast<double>(rest.end - rest.begin);
  return r;
}

// The motion from one pose to the next: its rates less the bias, the gravity directions at both
// ends, and the σ of their mismatch.
MotionResidual motion_residual(const ImuLog& log, const StaticInterval& from, const StaticInterval& to,
                               const RestEstimate& rest, const GyroPosesOptions& o) {
  MotionResidual m;
  for (std::size_t k = from.end; k < to.begin; ++k) {
    m.u.push_back((log.sample(k).gyro - rest.bias) / o.sensitivity);
    m.dt.push_back(static_cast<double>(log.t_ns[k] - log.t_ns[k - 1]) * 1e-9);
  }
  m.g_from = gravity_direction(from, o.accel);
  m.g_to = gravity_direction(to, o.accel);
  m.earth_up = rest.earth_up_rad_s;
  // Noise of the two gravity directions and of the integrated white rate noise over the motion.
  double motion_s = 0.0;
  for (double d : m.dt) motion_s += d;
  const double rate_noise = std::sqrt(rest.gyro_var) / o.sensitivity * std::sqrt(motion_s * median_dt_s(log));
  m.inv_sigma = 1.0 / std::sqrt(std::pow(direction_sigma(from, o.accel), 2) +
                                std::pow(direction_sigma(to, o.accel), 2) + rate_noise * rate_noise);
  return m;
}

std::vector<MotionResidual> build_motions(const ImuLog& log, const std::vector<StaticInterval>& poses,
                                          const RestEstimate& rest, const GyroPosesOptions& o) {
  std::vector<MotionResidual> motions;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i)
    motions.push_back(motion_residual(log, poses[i], poses[i + 1], rest, o));
  return motions;
}

// The weighted residual of one motion at the parameters p.
Eigen::Vector3d weighted_residual(const MotionResidual& m, const double* p) {
  double r[3];
  const double* pp[1] = {p};
  ceres::AutoDiffCostFunction<MotionResidual, 3, kPoseParams>(new MotionResidual(m)).Evaluate(pp, r, nullptr);
  return Eigen::Vector3d(r[0], r[1], r[2]);
}

// The report's row of each motion before the fit, with the nominal model (S = M = 0).
std::vector<GyroPoseFit> nominal_fits(const std::vector<MotionResidual>& motions) {
  const double nominal[kPoseParams] = {};
  std::vector<GyroPoseFit> fits;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    GyroPoseFit f;
    f.from = i;
    f.to = i + 1;
    f.sigma_rad = 1.0 / motions[i].inv_sigma;
    f.before_rad = weighted_residual(motions[i], nominal).norm() * f.sigma_rad;
    f.rotation_rad = angle_between(motions[i].g_from, motions[i].g_to);
    fits.push_back(f);
  }
  return fits;
}

// The fitted values; the problem keeps a pointer into them, so they stay where they were made.
struct PoseParameters {
  double p[kPoseParams] = {};
};

void build_problem(const std::vector<MotionResidual>& motions, const GyroPosesOptions& o, PoseParameters& x,
                   ceres::Problem& problem) {
  for (const auto& m : motions)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MotionResidual, 3, kPoseParams>(new MotionResidual(m)),
                             o.robust ? new ceres::HuberLoss(detail::kHuberScale) : nullptr, x.p);
}

// ---- Solve, take the bias again, solve again.

// The rest saw (I + S)(I + M) Ω sin L up, not Ω sin L up: with S and M known, the bias is taken
// again and the motions' rates moved by the change (0.004 °/h for 300 ppm, but it is free).
void refine_bias(const PoseParameters& x, const GyroPosesOptions& o, RestEstimate& rest,
                 std::vector<MotionResidual>& motions) {
  const double* p = x.p;
  Eigen::Matrix3d A;
  A << 1.0, p[3], p[4], p[5], 1.0, p[6], p[7], p[8], 1.0;
  A = Eigen::Vector3d(1.0 + p[0], 1.0 + p[1], 1.0 + p[2]).asDiagonal() * A;
  const Eigen::Vector3d refined = rest.gyro_mean - o.sensitivity * rest.earth_up_rad_s * (A * rest.up_b);
  for (auto& m : motions)
    for (auto& u : m.u) u += (rest.bias - refined) / o.sensitivity;
  rest.bias = refined;
}

// Fits S and M, refines the bias and the motions with them, and refits into `refit` (kept for the
// covariance); the refit's summary.
ceres::Solver::Summary solve_problem(const GyroPosesOptions& o, RestEstimate& rest,
                                     std::vector<MotionResidual>& motions, PoseParameters& x, ceres::Problem& refit) {
  const ceres::Solver::Options so = detail::calibration_solver_options();
  ceres::Solver::Summary summary;
  {
    ceres::Problem first;
    build_problem(motions, o, x, first);
    ceres::Solve(so, &first, &summary);
  }
  refine_bias(x, o, rest, motions);
  build_problem(motions, o, x, refit);
  ceres::Solve(so, &refit, &summary);
  return summary;
}

// ---- Results: the model, the residuals, the covariance, the status.

void fill_solution(const ceres::Solver::Summary& summary, const PoseParameters& x, std::size_t n_motions,
                   GyroPoseCalibration& out) {
  const double* p = x.p;
  out.solver = summary.BriefReport();
  out.model.scale_factor = Eigen::Vector3d(p[0], p[1], p[2]);
  out.model.misalignment << 0.0, p[3], p[4], p[5], 0.0, p[6], p[7], p[8], 0.0;
  out.reduced_chi2 = detail::reduced_chi_square(summary.final_cost, 3.0 * static_cast<double>(n_motions), kPoseParams);
}

// Each motion's residual angle at the solution, and the rms after and before the fit.
void fill_residuals(const std::vector<MotionResidual>& motions, const PoseParameters& x, GyroPoseCalibration& out) {
  double ss = 0.0, ss0 = 0.0;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    out.motions[i].residual_rad = weighted_residual(motions[i], x.p).norm() * out.motions[i].sigma_rad;
    ss += out.motions[i].residual_rad * out.motions[i].residual_rad;
    ss0 += out.motions[i].before_rad * out.motions[i].before_rad;
  }
  out.residual_rms_rad = std::sqrt(ss / static_cast<double>(motions.size()));
  out.residual_rms_before_rad = std::sqrt(ss0 / static_cast<double>(motions.size()));
}

// S and M from the fit; the bias from the rest: the noise of its mean and the horizontal Earth
// rate left in it (uniform heading). False when the motions leave the covariance undefined.
bool fill_covariance(ceres::Problem& refit, const PoseParameters& x, const RestEstimate& rest,
                     const GyroPosesOptions& o, GyroPoseCalibration& out) {
  const auto C = detail::inflated_covariance(refit, {{x.p, kPoseParams}}, out.reduced_chi2, detail::NullSpace::kDrop);
  if (!C) return false;
  out.covariance.block<kPoseParams, kPoseParams>(kGyroScale, kGyroScale) = (*C)[0];
  for (int a = 0; a < 3; ++a) {
    const double horizontal = o.sensitivity * earth_rate_rad_s() * std::cos(o.lat_rad) *
                              std::sqrt(std::max(0.0, 1.0 - rest.up_b[a] * rest.up_b[a]) / 2.0);
    out.covariance(kGyroBias + a, kGyroBias + a) = rest.gyro_var / rest.n_samples + horizontal * horizontal;
  }
  out.sigma = out.covariance.diagonal().cwiseSqrt();
  return true;
}

SolveStatus final_status(ceres::Problem& refit, const ceres::Solver::Summary& summary, GyroPoseCalibration& out) {
  out.condition_number = detail::scaled_condition_number(refit);
  if (!(out.condition_number < detail::kMaxConditionNumber))
    return {SolveStatus::Code::kInsufficientData,
            "the motions between the poses do not turn the IMU about every axis: add rotations about x, y and z"};
  if (summary.termination_type != ceres::CONVERGENCE) return {SolveStatus::Code::kNotConverged, summary.message};
  return {};
}

}  // namespace

GyroPoseCalibration calibrate_gyro_poses(const ImuLog& in, const std::vector<StaticInterval>& poses,
                                         const GyroPosesOptions& o) {
  GyroPoseCalibration out;
  ImuLog holder;
  const ImuLog& log = as_rates(in, holder);
  if (!check_session(poses, o, out)) return out;
  RestEstimate rest = rest_estimate(log, poses.front(), o);
  out.earth_rate_removed_rad_s = rest.earth_up_rad_s;
  out.model.sensitivity = o.sensitivity;
  std::vector<MotionResidual> motions = build_motions(log, poses, rest, o);
  out.motions = nominal_fits(motions);
  PoseParameters x;
  ceres::Problem refit;
  const ceres::Solver::Summary summary = solve_problem(o, rest, motions, x, refit);
  out.model.bias = rest.bias;
  fill_solution(summary, x, motions.size(), out);
  fill_residuals(motions, x, out);
  if (!fill_covariance(refit, x, rest, o, out)) {
    out.status = {SolveStatus::Code::kNumericalFailure,
                  "the covariance cannot be computed: the motions do not determine every parameter"};
    return out;
  }
  out.status = final_status(refit, summary, out);
  return out;
}

std::optional<double> gyro_nominal_from_poses(const ImuLog& log, const std::vector<StaticInterval>& poses,
                                              const TriadModel& accel) {
  if (poses.size() < 3 || !log.has_gyro()) return std::nullopt;
  const Eigen::Vector3d b = poses.front().gyro_mean;
  std::vector<double> ratios;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const Eigen::Vector3d g0 = correct(accel, poses[i].accel_mean).normalized(),
                          g1 = correct(accel, poses[i + 1].accel_mean).normalized();
    const double angle = std::acos(std::clamp(g0.dot(g1), -1.0, 1.0));
    if (angle < units::deg_to_rad(20.0)) continue;
    double turned = 0.0;
    for (std::size_t k = std::max<std::size_t>(poses[i].end, 1); k < poses[i + 1].begin; ++k) {
      const Eigen::Vector3d u(log.channel[0][k], log.channel[1][k], log.channel[2][k]);
      turned += (u - b).norm() * static_cast<double>(log.t_ns[k] - log.t_ns[k - 1]) * 1e-9;
    }
    if (turned > 0.0) ratios.push_back(turned / angle);
  }
  if (ratios.size() < 2) return std::nullopt;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  return ratios[ratios.size() / 2];
}

}  // namespace inswb::calib
