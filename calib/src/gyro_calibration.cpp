#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/calib/gyro_calibration.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

#include "conditioning.hpp"
#include "fit_covariance.hpp"
#include "solver_options.hpp"

namespace inswb::calib {
namespace {

using rotation_table::TableSegment;
using units::kPi;

// One window: ū = N (I + S)(I + M) ω̄ + b, ω̄ = ω_nb + (∫C_n_b/T) Rz(δα)ᵀ ω_ie (header).
struct WindowResidual {
  Eigen::Vector3d u_mean, w_nb, w_ie, inv_sigma;
  Eigen::Matrix3d IC;
  double N = 1.0;

  template <typename T>
  bool operator()(const T* p, const T* dalpha, T* r) const {
    using std::cos;
    using std::sin;
    const T c = cos(dalpha[0]), s = sin(dalpha[0]);
    const T e[3] = {c * w_ie.x() + s * w_ie.y(), -s * w_ie.x() + c * w_ie.y(), T(w_ie.z())};
    T om[3];
    for (int i = 0; i < 3; ++i) om[i] = T(w_nb[i]) + T(IC(i, 0)) * e[0] + T(IC(i, 1)) * e[1] + T(IC(i, 2)) * e[2];
    const T v[3] = {om[0] + p[6] * om[1] + p[7] * om[2], p[8] * om[0] + om[1] + p[9] * om[2],
                    p[10] * om[0] + p[11] * om[1] + om[2]};
    for (int i = 0; i < 3; ++i) r[i] = (T(u_mean[i]) - (T(N) * (T(1.0) + p[3 + i]) * v[i] + p[i])) * T(inv_sigma[i]);
    return true;
  }
};

TriadModel model_of(const double* p, double sensitivity) {
  TriadModel m;
  m.bias = Eigen::Vector3d(p[0], p[1], p[2]);
  m.scale_factor = Eigen::Vector3d(p[3], p[4], p[5]);
  m.misalignment << 0.0, p[6], p[7], p[8], 0.0, p[9], p[10], p[11], 0.0;
  m.sensitivity = sensitivity;
  return m;
}

template <typename... A>
std::string fmt(const char* f, A... a) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

// The run's mounting turned so that the table axis lies where the calibrated accelerometers see
// the vertical in its static windows (DESIGN: the body frame is the accelerometers').
rotation_table::TableRun refined_plan(const GyroRun& run, const GyroTableOptions& o, Eigen::Vector3d* axis_b) {
  rotation_table::TableRun plan = run.plan;
  const Eigen::Vector3d nominal = plan.mounting.C_b_t.row(2).transpose();
  *axis_b = nominal;
  if (!o.accel) return plan;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& w : run.segmentation.windows) {
    if (w.kind != TableSegment::Kind::kStatic) continue;
    f += correct(*o.accel, w.accel_mean);
    ++n;
  }
  if (n == 0) return plan;
  const Eigen::Vector3d up = f.normalized();  // at rest f points up
  const double angle = std::acos(std::clamp(up.dot(nominal), -1.0, 1.0));
  if (angle > 5.0 * kPi / 180.0)
    throw InputError(run.name, 0, 0,
                     fmt("the accelerometers see the table axis %.1f deg away from the planned mounting: check the "
                         "plan's 'mounting'",
                         angle * 180.0 / kPi));
  const Eigen::Matrix3d R_fix = Eigen::Quaterniond::FromTwoVectors(up, nominal).toRotationMatrix();
  plan.mounting.C_b_t = plan.mounting.C_b_t * R_fix;
  *axis_b = up;
  return plan;
}

// Each axis must be turned about, both ways, to separate its scale factor and misalignments.
std::string coverage_problem(const std::vector<Eigen::Vector3d>& axes, const std::vector<GyroRun>& runs) {
  static const char* kAxes = "xyz";
  for (int a = 0; a < 3; ++a) {
    double best = 0.0;
    for (std::size_t r = 0; r < runs.size(); ++r)
      for (const auto& w : runs[r].segmentation.windows)
        if (w.kind == TableSegment::Kind::kRate) best = std::max(best, std::abs(w.rate_rad_s * axes[r][a]));
    if (best < 1.0 * kPi / 180.0)
      return std::string("no rate plateau turns the ") + kAxes[a] + " gyro about its axis: add a run with " + kAxes[a] +
             " along the table axis";
  }
  return "";
}

void fill_sf_linearity(const std::vector<Eigen::Vector3d>& axes, GyroCalibration& out,
                       const std::vector<Eigen::Vector3d>& omegas) {
  for (int a = 0; a < 3; ++a) {
    double worst = 0.0, pos = 0.0, neg = 0.0;
    int n = 0, np = 0, nn = 0;
    for (std::size_t i = 0; i < out.windows.size(); ++i) {
      const GyroWindowFit& w = out.windows[i];
      if (w.kind != TableSegment::Kind::kRate || std::abs(axes[static_cast<std::size_t>(w.run)][a]) < 0.99) continue;
      const double e = w.residual_rad_s[a] / omegas[i][a];
      worst = std::max(worst, std::abs(e));
      ++n;
      if (omegas[i][a] > 0) {
        pos += e;
        ++np;
      } else {
        neg += e;
        ++nn;
      }
    }
    if (n >= 2) out.sf_nonlinearity_ppm[a] = worst * 1e6;
    if (np > 0 && nn > 0) out.sf_asymmetry_ppm[a] = (pos / np - neg / nn) * 1e6;
  }
}

// A zero-azimuth σ above this tells nothing a lab can use (the table's mark is set far better).
constexpr double kMaxUsefulAzimuthSigmaRad = 0.1;

// ‖∂r/∂α‖ of the weighted residuals at the solution, by central differences.
double azimuth_information(const std::vector<WindowResidual>& data, const double* p, double dalpha) {
  constexpr double h = 1e-6;
  double sum = 0.0;
  for (const auto& d : data) {
    double plus[3], minus[3];
    const double ap = dalpha + h, am = dalpha - h;
    d(p, &ap, plus);
    d(p, &am, minus);
    for (int i = 0; i < 3; ++i) sum += std::pow((plus[i] - minus[i]) / (2.0 * h), 2);
  }
  return std::sqrt(sum);
}

// ---- Build: every matched window as a residual of the model, and as a row of the report.

// Each run's plan with its mounting refined by the accelerometers, and the table axis that gives.
std::vector<rotation_table::TableRun> refined_plans(const std::vector<GyroRun>& runs, const GyroTableOptions& o,
                                                    std::vector<Eigen::Vector3d>& axes_b) {
  std::vector<rotation_table::TableRun> plans;
  for (const auto& run : runs) {
    Eigen::Vector3d axis;
    plans.push_back(refined_plan(run, o, &axis));
    axes_b.push_back(axis);
  }
  return plans;
}

// Per-sample noise from the static windows (log units): a turn window's spread is its changing
// rate, not noise, and must not set its weight.
Eigen::Vector3d static_sample_sigma(const GyroRun& run) {
  Eigen::Vector3d noise2 = Eigen::Vector3d::Zero();
  double n_static = 0.0;
  for (const auto& w : run.segmentation.windows) {
    if (w.kind != TableSegment::Kind::kStatic) continue;
    noise2 += w.gyro_sigma_mean.cwiseAbs2() * static_cast<double>(w.end - w.begin);
    n_static += 1.0;
  }
  return n_static > 0 ? Eigen::Vector3d((noise2 / n_static).cwiseSqrt()) : Eigen::Vector3d::Zero();
}

// The σ of a window's mean (log units); N: the nominal counts per rad/s (1 for SI logs).
Eigen::Vector3d window_mean_sigma(const rotation_table::MatchedWindow& w, const Eigen::Vector3d& sample_sigma,
                                  double N) {
  Eigen::Vector3d sigma_mean = w.kind == TableSegment::Kind::kTurn
                                   ? Eigen::Vector3d(sample_sigma / std::sqrt(static_cast<double>(w.end - w.begin)))
                                   : w.gyro_sigma_mean;
  if (N == 1.0) return sigma_mean;
  // Raw counts whose samples spread less than one count are quantization, not noise: without
  // dither a mean is only known to a uniform count (1/√12), however many samples it has
  // (measured: a 50 count/(deg/s) gyro at rest reads 0 throughout, and weights from its zero
  // spread sent the fit to 22 000 deg/h of residual).
  const double n = static_cast<double>(std::max<std::size_t>(1, w.end - w.begin));
  for (int a = 0; a < 3; ++a)
    if (sigma_mean[a] * std::sqrt(n) < 1.0) sigma_mean[a] = std::max(sigma_mean[a], 1.0 / std::sqrt(12.0));
  return sigma_mean;
}

// One window's residual, in the fit's rad/s: ū/N against the plan's ω̄ over the window.
WindowResidual window_residual(const rotation_table::MatchedWindow& w, const rotation_table::TableRun& plan,
                               const SiteReference& ref, const Eigen::Vector3d& sigma_mean, double N) {
  const double T = w.plan_end_s - w.plan_begin_s;
  const rotation_table::WindowKinematics k = rotation_table::window_kinematics(plan, w.plan_begin_s, w.plan_end_s);
  WindowResidual d;
  d.u_mean = w.gyro_mean / N;
  d.w_nb = k.dtheta_nb_b / T;
  d.IC = k.int_C_n_b / T;
  d.w_ie = ref.omega_ie_n;
  d.N = 1.0;
  // The noise of a window mean (rad/s), with a floor so that noise-free data keep finite weights.
  d.inv_sigma = (sigma_mean / N).cwiseMax(1e-12).cwiseInverse();
  return d;
}

// The report's row of a window before the fit: what the nominal model leaves of ω̄ [rad/s].
GyroWindowFit window_fit(int run, const rotation_table::MatchedWindow& w, const Eigen::Vector3d& sigma_mean,
                         const Eigen::Vector3d& omega_rad_s, const GyroTableOptions& o) {
  GyroWindowFit f;
  f.run = run;
  f.segment = w.segment;
  f.kind = w.kind;
  f.rate_rad_s = w.rate_rad_s;
  f.angle_rad = w.angle_rad;
  f.duration_s = w.plan_end_s - w.plan_begin_s;
  f.sigma_rad_s = sigma_mean / o.sensitivity;
  f.before_rad_s = (w.gyro_mean - o.initial_bias) / o.sensitivity - omega_rad_s;
  return f;
}

// Every window of every run, in one order: residual i, ω̄ i and report row i belong together.
struct TableWindows {
  std::vector<WindowResidual> residuals;
  std::vector<Eigen::Vector3d> omegas_rad_s;  // ω̄: the plan's rate plus the Earth rate, in b
  std::vector<GyroWindowFit> fits;
};

TableWindows build_windows(const std::vector<GyroRun>& runs, const std::vector<rotation_table::TableRun>& plans,
                           const SiteReference& ref, const GyroTableOptions& o) {
  TableWindows out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Eigen::Vector3d sample_sigma = static_sample_sigma(runs[r]);
    for (const auto& w : runs[r].segmentation.windows) {
      const Eigen::Vector3d sigma_mean = window_mean_sigma(w, sample_sigma, o.sensitivity);
      const WindowResidual& d =
          out.residuals.emplace_back(window_residual(w, plans[r], ref, sigma_mean, o.sensitivity));
      out.omegas_rad_s.push_back(d.w_nb + d.IC * ref.omega_ie_n);
      out.fits.push_back(window_fit(static_cast<int>(r), w, sigma_mean, out.omegas_rad_s.back(), o));
    }
  }
  return out;
}

// The fitted values: b/N, S and M in the kGyro* order, and the offset δα of the table's zero
// azimuth. The problem keeps pointers into them, so they stay where they were made.
struct TableParameters {
  double p[kGyroParams] = {};
  double dalpha_rad = 0.0;
};

// The fit works in rad/s whatever the input: raw counts are divided by the nominal N first, so
// that the bias (counts of order 10^4 against ppm-size scale factors) does not wreck the
// trust region's scaling (measured: counts at N = 2865 went from 16 deg/h with the nominal
// model to 22 000 deg/h "after", exit 0). The bias and its covariance return to counts at the end.
void initialize(const GyroTableOptions& o, TableParameters& x) {
  for (int a = 0; a < 3; ++a) x.p[kGyroBias + a] = o.initial_bias[a] / o.sensitivity;
}

void build_problem(const std::vector<WindowResidual>& windows, const GyroTableOptions& o, TableParameters& x,
                   ceres::Problem& problem) {
  for (const auto& d : windows)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<WindowResidual, 3, kGyroParams, 1>(new WindowResidual(d)),
                             o.robust ? new ceres::HuberLoss(detail::kHuberScale) : nullptr, x.p, &x.dalpha_rad);
  if (!o.estimate_azimuth) problem.SetParameterBlockConstant(&x.dalpha_rad);
}

// ---- Solve, and solve again with the azimuth held where the site cannot determine it.

struct TableSolve {
  ceres::Solver::Summary summary;
  bool azimuth_estimated = false;
  bool azimuth_observable = true;
  std::string azimuth_note;
  int free_parameters() const { return kGyroParams + (azimuth_estimated ? 1 : 0); }
};

// The azimuth acts only through the horizontal Earth rate Ω cos L. Its σ cannot be below the
// conditional 1/‖∂r/∂α‖ (weighted residuals); near a pole that exceeds any useful figure, and
// the SVD covariance would then report the null direction as a σ of zero.
void hold_azimuth_if_unobservable(const std::vector<WindowResidual>& windows, const GyroTableOptions& o,
                                  TableParameters& x, ceres::Problem& problem, TableSolve& s) {
  const double conditional_sigma = 1.0 / azimuth_information(windows, x.p, x.dalpha_rad);
  if (conditional_sigma < kMaxUsefulAzimuthSigmaRad) return;
  s.azimuth_observable = false;
  s.azimuth_note =
      fmt("the table azimuth is not observable at latitude %.2f deg: the horizontal Earth rate it acts through is "
          "%.3g deg/h, which these windows resolve to no better than %.3g deg; it is held at the plan's zero, and the "
          "bias, scale factors and misalignments do not depend on it",
          units::rad_to_deg(o.site.lat_rad), units::rad_s_to_deg_h(earth_rate_rad_s() * std::cos(o.site.lat_rad)),
          units::rad_to_deg(conditional_sigma));
  x.dalpha_rad = 0.0;
  s.azimuth_estimated = false;
  problem.SetParameterBlockConstant(&x.dalpha_rad);
  ceres::Solve(detail::calibration_solver_options(), &problem, &s.summary);
}

TableSolve solve_problem(const std::vector<WindowResidual>& windows, const GyroTableOptions& o, TableParameters& x,
                         ceres::Problem& problem) {
  TableSolve s;
  s.azimuth_estimated = o.estimate_azimuth;
  ceres::Solve(detail::calibration_solver_options(), &problem, &s.summary);
  if (s.azimuth_estimated) hold_azimuth_if_unobservable(windows, o, x, problem, s);
  return s;
}

// ---- Results: the model in the output's units, the residuals, the covariance, the status.

void fill_solution(const TableSolve& s, const TableParameters& x, std::size_t n_windows,
                   const std::vector<GyroRun>& runs, const GyroTableOptions& o, GyroCalibration& out) {
  out.solver = s.summary.BriefReport();
  out.reduced_chi2 =
      detail::reduced_chi_square(s.summary.final_cost, static_cast<double>(3 * n_windows), s.free_parameters());
  out.model = model_of(x.p, o.sensitivity);
  out.model.bias *= o.sensitivity;
  out.azimuth_rad = runs.front().plan.zero_azimuth_rad + x.dalpha_rad;
  out.azimuth_estimated = s.azimuth_estimated;
  out.azimuth_observable = s.azimuth_observable;
  out.azimuth_note = s.azimuth_note;
}

// Each window's residual at the solution back in rad/s, and the rms after and before the fit.
void fill_residuals(const std::vector<WindowResidual>& windows, const TableParameters& x, GyroCalibration& out) {
  double ss = 0.0, ss0 = 0.0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    double r[3];
    const double* params[2] = {x.p, &x.dalpha_rad};
    ceres::AutoDiffCostFunction<WindowResidual, 3, kGyroParams, 1>(new WindowResidual(windows[i]))
        .Evaluate(params, r, nullptr);
    for (int a = 0; a < 3; ++a) out.windows[i].residual_rad_s[a] = r[a] / windows[i].inv_sigma[a];
    ss += out.windows[i].residual_rad_s.squaredNorm();
    ss0 += out.windows[i].before_rad_s.squaredNorm();
  }
  out.residual_rms_rad_s = std::sqrt(ss / (3.0 * static_cast<double>(windows.size())));
  out.residual_rms_before_rad_s = std::sqrt(ss0 / (3.0 * static_cast<double>(windows.size())));
}

// The parameters' covariance with the bias back in counts, M widened by the accelerometers' own
// frame uncertainty, and the azimuth's σ. False when the windows leave it undefined.
bool fill_covariance(ceres::Problem& problem, const TableParameters& x, const GyroTableOptions& o,
                     GyroCalibration& out) {
  std::vector<detail::ParameterBlock> blocks = {{x.p, kGyroParams}};
  if (out.azimuth_estimated) blocks.push_back({&x.dalpha_rad, 1});
  const auto C = detail::inflated_covariance(problem, blocks, out.reduced_chi2, detail::NullSpace::kDrop);
  if (!C) return false;
  const auto to_output = [N = o.sensitivity](int i) { return i < kGyroScale ? N : 1.0; };  // the bias block: N
  for (int i = 0; i < kGyroParams; ++i)
    for (int j = 0; j < kGyroParams; ++j) out.covariance(i, j) = (*C)[0](i, j) * to_output(i) * to_output(j);
  if (o.accel)
    for (int i = kGyroMisalignment; i < kGyroParams; ++i)
      out.covariance(i, i) += o.accel_axis_sigma_rad * o.accel_axis_sigma_rad;
  out.sigma = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.azimuth_sigma_rad = out.azimuth_estimated ? std::sqrt(std::max(0.0, (*C)[1](0, 0))) : 0.0;
  if (!out.azimuth_observable) out.azimuth_sigma_rad = NAN;
  return true;
}

// Conditioning of the weighted Jacobian (columns scaled, the free parameters' only): a plan that
// cannot separate the parameters shows here before it shows as nonsense.
SolveStatus final_status(ceres::Problem& problem, const TableSolve& s, GyroCalibration& out) {
  out.condition_number = detail::scaled_condition_number(problem, s.free_parameters());
  if (!(out.condition_number < detail::kMaxConditionNumber))
    return {SolveStatus::Code::kInsufficientData,
            fmt("the plan does not determine every parameter (condition number %.3g)", out.condition_number) +
                (s.azimuth_estimated ? ": give the table's zero azimuth in the plan" : "")};
  if (s.summary.termination_type != ceres::CONVERGENCE) return {SolveStatus::Code::kNotConverged, s.summary.message};
  return {};
}

}  // namespace

const char* gyro_parameter_name(int i) {
  static const char* kNames[] = {"bias_x",          "bias_y",          "bias_z",          "scale_factor_x",
                                 "scale_factor_y",  "scale_factor_z",  "misalignment_xy", "misalignment_xz",
                                 "misalignment_yx", "misalignment_yz", "misalignment_zx", "misalignment_zy"};
  return kNames[i];
}

GyroCalibration calibrate_gyro_table(const std::vector<GyroRun>& runs, const GyroTableOptions& o) {
  GyroCalibration out;
  const SiteReference ref = site_reference(o.site);
  const std::vector<rotation_table::TableRun> plans = refined_plans(runs, o, out.table_axis_b);
  if (const std::string why = coverage_problem(out.table_axis_b, runs); !why.empty()) {
    out.status = {SolveStatus::Code::kInsufficientData, why};
    return out;
  }
  const TableWindows windows = build_windows(runs, plans, ref, o);
  out.windows = windows.fits;
  if (windows.residuals.size() * 3 < static_cast<std::size_t>(kGyroParams) + 3) {
    out.status = {SolveStatus::Code::kInsufficientData,
                  std::to_string(windows.residuals.size()) + " matched windows: too few for 12 parameters"};
    return out;
  }
  TableParameters x;
  initialize(o, x);
  ceres::Problem problem;
  build_problem(windows.residuals, o, x, problem);
  const TableSolve s = solve_problem(windows.residuals, o, x, problem);
  fill_solution(s, x, windows.residuals.size(), runs, o, out);
  fill_residuals(windows.residuals, x, out);
  fill_sf_linearity(out.table_axis_b, out, windows.omegas_rad_s);
  if (!fill_covariance(problem, x, o, out)) {
    out.status = {SolveStatus::Code::kNumericalFailure,
                  "the covariance cannot be computed: the windows do not determine every parameter"};
    return out;
  }
  out.status = final_status(problem, s, out);
  return out;
}

}  // namespace inswb::calib
