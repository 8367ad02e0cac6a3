#include <inswb/calib/gyro_poses.hpp>
#include <inswb/devices/units.hpp>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <inswb/devices/site.hpp>

#include "conditioning.hpp"
#include "solver_options.hpp"

namespace inswb::calib {
namespace {

// One motion: integrate ω_nb = ((I + S)(I + M))⁻¹ (u − b)/N − Ω sin L · up (the Earth rate's
// vertical part, up carried along as the body turns; the horizontal part is unknown without a
// heading and left out) sample by sample, and compare Rᵀ g_from with g_to, unit vectors in b.
struct MotionResidual {
  std::vector<Eigen::Vector3d> u;    // (u − b)/N [rad/s]
  std::vector<double> dt;
  Eigen::Vector3d g_from, g_to;
  double earth_up = 0.0;             // Ω sin L [rad/s]
  double inv_sigma = 1.0;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    Eigen::Matrix<T, 3, 3> A;
    A << T(1.0), p[3], p[4], p[5], T(1.0), p[6], p[7], p[8], T(1.0);
    const Eigen::Matrix<T, 3, 3> F = Eigen::Matrix<T, 3, 1>(T(1.0) + p[0], T(1.0) + p[1], T(1.0) + p[2]).asDiagonal() * A;
    const Eigen::Matrix<T, 3, 3> K = F.inverse();
    T q[4] = {T(1.0), T(0.0), T(0.0), T(0.0)};
    for (std::size_t k = 0; k < u.size(); ++k) {
      const T qc[4] = {q[0], -q[1], -q[2], -q[3]};
      const T up0[3] = {T(g_from.x()), T(g_from.y()), T(g_from.z())};
      T up[3];
      ceres::UnitQuaternionRotatePoint(qc, up0, up);  // the start's up, in the body at k
      const Eigen::Matrix<T, 3, 1> th = (K * u[k].cast<T>() - T(earth_up) * Eigen::Matrix<T, 3, 1>(up[0], up[1], up[2])) * T(dt[k]);
      T dq[4], qn[4];
      ceres::AngleAxisToQuaternion(th.data(), dq);
      ceres::QuaternionProduct(q, dq, qn);  // body at k relative to the body at the start
      for (int i = 0; i < 4; ++i) q[i] = qn[i];
    }
    T R[9];
    ceres::QuaternionToRotation(q, R);  // row-major: v_from = R v_to
    for (int i = 0; i < 3; ++i) {
      const T pred = R[0 * 3 + i] * T(g_from.x()) + R[1 * 3 + i] * T(g_from.y()) + R[2 * 3 + i] * T(g_from.z());  // Rᵀ g_from
      r[i] = (T(g_to[i]) - pred) * T(inv_sigma);
    }
    return true;
  }
};

Eigen::Vector3d gravity_direction(const StaticInterval& iv, const TriadModel& accel) { return correct(accel, iv.accel_mean).normalized(); }

double direction_sigma(const StaticInterval& iv, const TriadModel& accel) {
  const double n = static_cast<double>(std::max<std::size_t>(1, iv.end - iv.begin));
  const Eigen::Vector3d f = correct(accel, iv.accel_mean);
  const double s = (accel.correction_matrix() * iv.accel_std).norm() / std::sqrt(3.0 * n);
  return std::max(s / f.norm(), 1e-9);
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

}  // namespace

GyroPoseCalibration calibrate_gyro_poses(const ImuLog& in, const std::vector<StaticInterval>& poses, const GyroPosesOptions& o) {
  GyroPoseCalibration out;
  ImuLog holder;
  const ImuLog& log = as_rates(in, holder);
  if (poses.size() < 6) {
    out.status = {SolveStatus::Code::kInsufficientData, std::to_string(poses.size()) + " static poses: at least 6 (12 or more recommended) are needed"};
    return out;
  }
  const StaticInterval& rest = poses.front();
  out.initial_rest_s = rest.t_end_s - rest.t_begin_s;
  if (out.initial_rest_s < o.min_initial_rest_s) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the first rest lasts %.1f s: the gyro bias needs at least %.1f s of rest at the start", out.initial_rest_s, o.min_initial_rest_s);
    out.status = {SolveStatus::Code::kInsufficientData, buf};
    return out;
  }
  // Bias from the initial rest, less the Earth rate's vertical part (known from the accelerometers;
  // its horizontal part, at most Ω cos L, stays unknown and goes into the bias σ).
  const Eigen::Vector3d up = gravity_direction(rest, o.accel);
  const double W = earth_rate_rad_s();
  out.earth_rate_removed_rad_s = W * std::sin(o.lat_rad);
  Eigen::Vector3d bias = rest.gyro_mean - o.sensitivity * out.earth_rate_removed_rad_s * up;
  out.model.bias = bias;
  out.model.sensitivity = o.sensitivity;
  double gyro_var = 0.0;  // per-sample rate noise from the rest [output units²]
  {
    Eigen::Vector3d s = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
    for (std::size_t k = rest.begin; k < rest.end; ++k) {
      s += log.sample(k).gyro;
      s2 += log.sample(k).gyro.cwiseAbs2();
    }
    const double n = static_cast<double>(rest.end - rest.begin);
    gyro_var = (s2 / n - (s / n).cwiseAbs2()).cwiseMax(0.0).sum() / 3.0;
  }

  double p[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  ceres::Problem problem;
  std::vector<MotionResidual> data;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    MotionResidual m;
    for (std::size_t k = poses[i].end; k < poses[i + 1].begin; ++k) {
      m.u.push_back((log.sample(k).gyro - bias) / o.sensitivity);
      m.dt.push_back(static_cast<double>(log.t_ns[k] - log.t_ns[k - 1]) * 1e-9);
    }
    m.g_from = gravity_direction(poses[i], o.accel);
    m.g_to = gravity_direction(poses[i + 1], o.accel);
    m.earth_up = out.earth_rate_removed_rad_s;
    // Noise of the two gravity directions and of the integrated white rate noise over the motion.
    double motion_s = 0.0;
    for (double d : m.dt) motion_s += d;
    const double rate_noise = std::sqrt(gyro_var) / o.sensitivity * std::sqrt(motion_s * median_dt_s(log));
    m.inv_sigma = 1.0 / std::sqrt(std::pow(direction_sigma(poses[i], o.accel), 2) + std::pow(direction_sigma(poses[i + 1], o.accel), 2) +
                                  rate_noise * rate_noise);
    data.push_back(m);
  }
  for (const auto& m : data)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MotionResidual, 3, 9>(new MotionResidual(m)),
                             o.robust ? new ceres::HuberLoss(detail::kHuberScale) : nullptr, p);
  double nominal[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < data.size(); ++i) {
    double r[3];
    const double* pp[1] = {nominal};
    ceres::AutoDiffCostFunction<MotionResidual, 3, 9>(new MotionResidual(data[i])).Evaluate(pp, r, nullptr);
    GyroPoseFit f;
    f.from = i;
    f.to = i + 1;
    f.sigma_rad = 1.0 / data[i].inv_sigma;
    f.before_rad = Eigen::Vector3d(r[0], r[1], r[2]).norm() * f.sigma_rad;
    f.rotation_rad = angle_between(data[i].g_from, data[i].g_to);
    out.motions.push_back(f);
  }
  const ceres::Solver::Options so = detail::calibration_solver_options();
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  // The rest saw (I + S)(I + M) Ω sin L up, not Ω sin L up: with S and M known, the bias is taken
  // again and the motions refitted once (0.004 °/h for 300 ppm, but it is free).
  ceres::Problem refit;
  {
    Eigen::Matrix3d A;
    A << 1.0, p[3], p[4], p[5], 1.0, p[6], p[7], p[8], 1.0;
    A = Eigen::Vector3d(1.0 + p[0], 1.0 + p[1], 1.0 + p[2]).asDiagonal() * A;
    const Eigen::Vector3d refined = rest.gyro_mean - o.sensitivity * out.earth_rate_removed_rad_s * (A * up);
    for (auto& m : data)
      for (auto& u : m.u) u += (bias - refined) / o.sensitivity;
    bias = refined;
    out.model.bias = bias;
    for (const auto& m : data)
      refit.AddResidualBlock(new ceres::AutoDiffCostFunction<MotionResidual, 3, 9>(new MotionResidual(m)), o.robust ? new ceres::HuberLoss(detail::kHuberScale) : nullptr, p);
    ceres::Solve(so, &refit, &summary);
  }
  out.solver = summary.BriefReport();
  out.model.scale_factor = Eigen::Vector3d(p[0], p[1], p[2]);
  out.model.misalignment << 0.0, p[3], p[4], p[5], 0.0, p[6], p[7], p[8], 0.0;
  const double dof = 3.0 * static_cast<double>(data.size()) - 9.0;
  out.reduced_chi2 = dof > 0 ? 2.0 * summary.final_cost / dof : 0.0;
  double ss = 0.0, ss0 = 0.0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    double r[3];
    const double* pp[1] = {p};
    ceres::AutoDiffCostFunction<MotionResidual, 3, 9>(new MotionResidual(data[i])).Evaluate(pp, r, nullptr);
    out.motions[i].residual_rad = Eigen::Vector3d(r[0], r[1], r[2]).norm() * out.motions[i].sigma_rad;
    ss += out.motions[i].residual_rad * out.motions[i].residual_rad;
    ss0 += out.motions[i].before_rad * out.motions[i].before_rad;
  }
  out.residual_rms_rad = std::sqrt(ss / static_cast<double>(data.size()));
  out.residual_rms_before_rad = std::sqrt(ss0 / static_cast<double>(data.size()));

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  double C[81];
  const std::vector<std::pair<const double*, const double*>> blocks = {{p, p}};
  if (!cov.Compute(blocks, &refit) || !cov.GetCovarianceBlock(p, p, C)) {
    out.status = {SolveStatus::Code::kNumericalFailure, "the covariance cannot be computed: the motions do not determine every parameter"};
    return out;
  }
  const double inflate = std::max(1.0, out.reduced_chi2);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) out.covariance(3 + i, 3 + j) = C[i * 9 + j] * inflate;
  // Bias: the noise of the rest mean and the horizontal Earth rate left in it (uniform heading).
  const double n_rest = static_cast<double>(rest.end - rest.begin);
  for (int a = 0; a < 3; ++a) {
    const double horizontal = o.sensitivity * W * std::cos(o.lat_rad) * std::sqrt(std::max(0.0, 1.0 - up[a] * up[a]) / 2.0);
    out.covariance(a, a) = gyro_var / n_rest + horizontal * horizontal;
  }
  out.sigma = out.covariance.diagonal().cwiseSqrt();
  out.condition_number = detail::scaled_condition_number(refit);
  if (!(out.condition_number < detail::kMaxConditionNumber)) {
    out.status = {SolveStatus::Code::kInsufficientData, "the motions between the poses do not turn the IMU about every axis: add rotations about x, y and z"};
    return out;
  }
  if (summary.termination_type != ceres::CONVERGENCE) out.status = {SolveStatus::Code::kNotConverged, summary.message};
  return out;
}

std::optional<double> gyro_nominal_from_poses(const ImuLog& log, const std::vector<StaticInterval>& poses, const TriadModel& accel) {
  if (poses.size() < 3 || !log.has_gyro()) return std::nullopt;
  const Eigen::Vector3d b = poses.front().gyro_mean;
  std::vector<double> ratios;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const Eigen::Vector3d g0 = correct(accel, poses[i].accel_mean).normalized(), g1 = correct(accel, poses[i + 1].accel_mean).normalized();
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
