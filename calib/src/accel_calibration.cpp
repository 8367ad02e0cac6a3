#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <inswb/calib/accel_calibration.hpp>
#include <inswb/devices/units.hpp>

#include "accel_residual.hpp"
#include "conditioning.hpp"
#include "fit_covariance.hpp"
#include "solver_options.hpp"

namespace inswb::calib {
namespace {

constexpr double kPlanMatchDeg = 30.0;  // a rest belongs to the planned pose within this angle

TriadModel model_of(const double* p, double sensitivity) {
  TriadModel m;
  m.bias = Eigen::Vector3d(p[0], p[1], p[2]);
  m.scale_factor = Eigen::Vector3d(p[3], p[4], p[5]);
  m.misalignment.setZero();
  m.misalignment(1, 0) = p[6];
  m.misalignment(2, 0) = p[7];
  m.misalignment(2, 1) = p[8];
  m.sensitivity = sensitivity;
  return m;
}

double pose_sigma(const StaticInterval& iv, double sensitivity, double g) {
  const double n = static_cast<double>(std::max<std::size_t>(1, iv.end - iv.begin));
  const double s = std::sqrt(iv.accel_std.squaredNorm() / 3.0 / n) / sensitivity;
  return std::max(s, 1e-9 * g);  // noise-free data: a floor keeps the weights finite
}

// Each axis must see gravity along a good part of ±g to separate its bias from its scale factor.
// Directions from the nominal model (offset-binary counts are meaningless until the offset goes).
std::string coverage_problem(const std::vector<StaticInterval>& poses, const AccelCalibrationOptions& o) {
  static const char* kAxes = "xyz";
  for (int a = 0; a < 3; ++a) {
    double lo = 1.0, hi = -1.0;
    for (const auto& p : poses) {
      const Eigen::Vector3d f = (p.accel_mean - o.initial_bias) / o.sensitivity;
      const double c = f[a] / std::max(f.norm(), 1e-300);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
    if (hi - lo < 1.0)
      return std::string("the poses put gravity on the ") + kAxes[a] + " axis only between " + std::to_string(lo) +
             " g and " + std::to_string(hi) + " g: add poses with " + kAxes[a] + " up and " + kAxes[a] + " down";
  }
  return "";
}

// The 9×9 covariance of the parameters into `out` (widened by a fit worse than its noise);
// false when the poses do not determine it.
bool fill_covariance(ceres::Problem& problem, const double* p, AccelCalibration& out) {
  const auto C =
      detail::inflated_covariance(problem, {{p, kAccelParams}}, out.reduced_chi2, detail::NullSpace::kRefuse);
  if (!C) return false;
  out.covariance = (*C)[0];
  out.sigma = out.covariance.diagonal().cwiseSqrt();
  return true;
}

// |f| − g at every pose after calibration and with the nominal model, and their rms.
void fill_pose_fits(const std::vector<StaticInterval>& poses, const std::vector<double>& sigmas,
                    const AccelCalibrationOptions& o, AccelCalibration& out) {
  double ss = 0.0, ss0 = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    PoseFit f;
    f.residual_mps2 = correct(out.model, poses[i].accel_mean).norm() - o.g_mps2;
    f.before_mps2 = ((poses[i].accel_mean - o.initial_bias) / o.sensitivity).norm() - o.g_mps2;
    f.sigma_mps2 = sigmas[i];
    ss += f.residual_mps2 * f.residual_mps2;
    ss0 += f.before_mps2 * f.before_mps2;
    out.poses.push_back(f);
  }
  out.residual_rms_mps2 = std::sqrt(ss / static_cast<double>(poses.size()));
  out.residual_rms_before_mps2 = std::sqrt(ss0 / static_cast<double>(poses.size()));
}

}  // namespace

const char* accel_parameter_name(int i) {
  static const char* kNames[] = {"bias_x",          "bias_y",          "bias_z",
                                 "scale_factor_x",  "scale_factor_y",  "scale_factor_z",
                                 "misalignment_yx", "misalignment_zx", "misalignment_zy"};
  return kNames[i];
}

AccelCalibration calibrate_accel(const std::vector<StaticInterval>& poses, const AccelCalibrationOptions& o) {
  AccelCalibration out;
  if (poses.size() < static_cast<std::size_t>(kAccelParams)) {
    out.status = {SolveStatus::Code::kInsufficientData,
                  std::to_string(poses.size()) + " static poses; 9 unknowns need at least 9 (12 or more recommended)"};
    return out;
  }
  if (const std::string why = coverage_problem(poses, o); !why.empty()) {
    out.status = {SolveStatus::Code::kInsufficientData, why};
    return out;
  }
  double p[kAccelParams] = {o.initial_bias.x(), o.initial_bias.y(), o.initial_bias.z(), 0, 0, 0, 0, 0, 0};
  ceres::Problem problem;
  std::vector<double> sigmas;
  for (const auto& iv : poses) {
    const double s = pose_sigma(iv, o.sensitivity, o.g_mps2);
    sigmas.push_back(s);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<detail::AccelPoseResidual, 1, kAccelParams>(
                                 new detail::AccelPoseResidual(iv.accel_mean, o.g_mps2, 1.0 / s, 1.0 / o.sensitivity)),
                             o.robust ? new ceres::HuberLoss(detail::kHuberScale) : nullptr, p);
  }
  const ceres::Solver::Options so = detail::calibration_solver_options();
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.solver = summary.BriefReport();
  out.model = model_of(p, o.sensitivity);
  out.reduced_chi2 = detail::reduced_chi_square(summary.final_cost, static_cast<double>(poses.size()), kAccelParams);

  // Do the poses determine every parameter?
  out.condition_number = detail::scaled_condition_number(problem);
  if (!(out.condition_number < detail::kMaxConditionNumber)) {
    out.status = {SolveStatus::Code::kInsufficientData,
                  "the poses do not determine all nine parameters (condition number " +
                      std::to_string(out.condition_number) + "): add poses with every axis up, down and tilted"};
    return out;
  }

  if (!fill_covariance(problem, p, out)) {
    out.status = {SolveStatus::Code::kNumericalFailure, "the covariance could not be computed"};
    return out;
  }
  fill_pose_fits(poses, sigmas, o, out);
  out.status = summary.termination_type == ceres::CONVERGENCE
                   ? SolveStatus{}
                   : SolveStatus{SolveStatus::Code::kNotConverged, out.solver};
  return out;
}

PlannedMatch match_plan(const std::vector<StaticInterval>& intervals, const std::vector<PlannedPose>& plan,
                        const AccelCalibrationOptions& o) {
  PlannedMatch m;
  std::vector<int> hits(plan.size(), 0);
  const double min_cos = std::cos(units::deg_to_rad(kPlanMatchDeg));
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const Eigen::Vector3d f = ((intervals[i].accel_mean - o.initial_bias) / o.sensitivity).normalized();  // points up
    std::size_t best = 0;
    double best_cos = -2.0;
    for (std::size_t j = 0; j < plan.size(); ++j) {
      const double c = f.dot(plan[j].up_b);
      if (c > best_cos) {
        best_cos = c;
        best = j;
      }
    }
    if (best_cos < min_cos) {
      m.problems.push_back("the rest at " + std::to_string(intervals[i].t_begin_s) +
                           " s matches no planned pose (nearest " + plan[best].name + ", " +
                           std::to_string(units::rad_to_deg(std::acos(std::max(-1.0, best_cos)))) + " deg away)");
      m.pose_of_interval.push_back(plan.size());
      continue;
    }
    m.pose_of_interval.push_back(best);
    ++hits[best];
  }
  for (std::size_t j = 0; j < plan.size(); ++j) {
    if (!hits[j]) m.problems.push_back("planned pose " + plan[j].name + " was not found in the log");
  }
  return m;
}

AccelCalibration calibrate_accel_planned(const std::vector<StaticInterval>& poses,
                                         const std::vector<Eigen::Vector3d>& up_b, const AccelCalibrationOptions& o,
                                         Eigen::Vector3d* fixture_rotation) {
  AccelCalibration out;
  if (poses.size() < 6 || up_b.size() != poses.size()) {
    out.status = {SolveStatus::Code::kInsufficientData,
                  std::to_string(poses.size()) + " planned poses found; 12 unknowns need at least 6"};
    return out;
  }
  double p[kAccelParams] = {o.initial_bias.x(), o.initial_bias.y(), o.initial_bias.z(), 0, 0, 0, 0, 0, 0};
  double delta[3] = {0, 0, 0};
  ceres::Problem problem;
  std::vector<double> sigmas;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double s = pose_sigma(poses[i], o.sensitivity, o.g_mps2);
    sigmas.push_back(s);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<detail::AccelPlannedResidual, 3, kAccelParams, 3>(
            new detail::AccelPlannedResidual(poses[i].accel_mean, up_b[i], o.g_mps2, 1.0 / s, 1.0 / o.sensitivity)),
        o.robust ? new ceres::HuberLoss(detail::kHuberScale) : nullptr, p, delta);
  }
  const ceres::Solver::Options so = detail::calibration_solver_options();
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.solver = summary.BriefReport();
  out.model = model_of(p, o.sensitivity);
  out.reduced_chi2 =
      detail::reduced_chi_square(summary.final_cost, 3.0 * static_cast<double>(poses.size()), kAccelParams + 3);
  if (!fill_covariance(problem, p, out)) {
    out.status = {SolveStatus::Code::kInsufficientData, "the planned poses do not determine all parameters"};
    return out;
  }
  fill_pose_fits(poses, sigmas, o, out);
  if (fixture_rotation) *fixture_rotation = Eigen::Vector3d(delta[0], delta[1], delta[2]);
  out.status = summary.termination_type == ceres::CONVERGENCE
                   ? SolveStatus{}
                   : SolveStatus{SolveStatus::Code::kNotConverged, out.solver};
  return out;
}

AccelSession calibrate_accel_auto(const ImuLog& log, const AccelCalibrationOptions& o,
                                  const StaticDetectionOptions& d) {
  std::vector<double> factors = {2, 3, 4, 6, 8, 12, 16, 24, 32};
  if (d.threshold_factor) factors = {*d.threshold_factor};
  AccelSession best;
  double best_se = INFINITY;
  bool have = false;
  for (double f : factors) {
    StaticDetection det = detect_static(log, f, d);
    if (det.intervals.size() < 12 && factors.size() > 1) continue;
    AccelCalibration cal = calibrate_accel(det.intervals, o);
    if (!cal.status.usable()) {
      if (!have) best = {std::move(det), std::move(cal)};
      continue;
    }
    double ssr = 0.0;
    for (const auto& p : cal.poses) ssr += p.residual_mps2 * p.residual_mps2;
    const double se = std::sqrt(ssr / static_cast<double>(cal.poses.size() - kAccelParams));
    if (!have || !best.calibration.status.usable() || se < best_se) {
      best_se = se;
      best = {std::move(det), std::move(cal)};
      have = true;
    }
  }
  if (!have && best.detection.intervals.empty()) {
    best.detection = detect_static(log, factors.back(), d);
    best.calibration = calibrate_accel(best.detection.intervals, o);
  }
  return best;
}

}  // namespace inswb::calib

namespace inswb::calib {

std::optional<NominalFromData> nominal_from_poses(const std::vector<StaticInterval>& poses, double g_mps2) {
  if (poses.size() < 4) return std::nullopt;
  Eigen::MatrixXd A(poses.size(), 4);
  Eigen::VectorXd y(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d& u = poses[i].accel_mean;
    A.row(static_cast<Eigen::Index>(i)) << 2.0 * u.transpose(), 1.0;
    y[static_cast<Eigen::Index>(i)] = u.squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv[3] > 1e-9 * sv[0])) return std::nullopt;  // the poses lie (nearly) on a plane
  const Eigen::Vector4d x = svd.solve(y);
  const double r2 = x[3] + x.head<3>().squaredNorm();
  if (!(r2 > 0.0)) return std::nullopt;
  NominalFromData n;
  n.offset = x.head<3>();
  n.sensitivity = std::sqrt(r2) / g_mps2;
  return n;
}

}  // namespace inswb::calib
