// `inswb calibrate gyro LOG... --plan PLAN.yaml -o DIR`: gyro calibration on the EVO-20M from one
// log per planned run (docs/calibration.md "Gyroscope"); gyro_calibration.json as DESIGN specifies.
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/config_yaml.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/calib/gyro_calibration.hpp>
#include <inswb/calib/gyro_poses.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/units.hpp>
#include <inswb/rotation_table/segmentation.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "gyro_command.hpp"
#include "gyro_output.hpp"

namespace inswb::app::detail {
namespace {

// Plan runs matched to the logs: by the plan's `log` names when every run has one, else in order.
std::vector<std::size_t> match_logs(const TablePlan& plan, const std::vector<std::string>& logs, const std::string& plan_file) {
  if (logs.size() != plan.runs.size())
    throw InputError(plan_file, 0, 0, "the plan has " + std::to_string(plan.runs.size()) + " runs but " + std::to_string(logs.size()) + " logs were given");
  std::vector<std::size_t> run_of_log(logs.size());
  const bool named = std::all_of(plan.runs.begin(), plan.runs.end(), [](const TablePlanRun& r) { return !r.log.empty(); });
  for (std::size_t i = 0; i < logs.size(); ++i) {
    run_of_log[i] = i;
    if (!named) continue;
    const std::string base = std::filesystem::path(logs[i]).filename().string();
    const auto it = std::find_if(plan.runs.begin(), plan.runs.end(), [&](const TablePlanRun& r) { return std::filesystem::path(r.log).filename() == base; });
    if (it == plan.runs.end()) throw InputError(logs[i], 0, 0, "no run of the plan names this log");
    run_of_log[i] = static_cast<std::size_t>(it - plan.runs.begin());
  }
  return run_of_log;
}

// The gyro's nominal scale and zero-rate output: the profile's for raw counts, 1 and 0 for SI.
struct GyroNominal {
  bool counts = false;
  double sensitivity = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool from_data = false;   // no profile: found from the plan's fastest plateau
};
// `plan`: the table run of this log, whose plateaus give the scale of raw counts without a profile.
GyroNominal gyro_nominal(const ImuLog& log, const ResolvedInput& in, const std::string& file,
                         const rotation_table::TableRun* plan = nullptr, std::ostream* err = nullptr) {
  GyroNominal g;
  g.counts = log.gyro_signal == Signal::kCounts;
  if (!g.counts) return g;
  if ((!in.profile || in.profile->gyro.output != Signal::kCounts) && plan) {
    const auto n = rotation_table::gyro_nominal_from_run(log, *plan);
    if (!n) throw InputError(file, 0, 0, "raw counts without a --profile, and the run's plan has no rate plateau to find the scale from");
    g.sensitivity = n->sensitivity;
    g.offset = n->offset;
    g.from_data = true;
    if (err) *err << "inswb: " << file << ": raw counts without a profile: nominal sensitivity " << n->sensitivity
                  << " counts/(rad/s) from the plan's fastest plateau\n";
    return g;
  }
  if (!in.profile || in.profile->gyro.output != Signal::kCounts)
    throw InputError(file, 0, 0, "raw counts: give a --profile with the gyro's nominal sensitivity (without a table plan the scale cannot come from the data)");
  g.sensitivity = in.profile->gyro.sensitivity;
  g.offset = in.profile->C_s_b * in.profile->gyro.offset_counts;
  return g;
}

}  // namespace

void validate(const GyroArgs& a) {
  require_range("--guard", a.guard_s, 0.0, 1e4, true);
  require_range("--threshold", a.threshold, 1.0, 1e6);
  require_range("--min-rest", a.min_rest_s, 0.0, 1e5);
  require_range("--min-initial-rest", a.min_initial_rest_s, 0.0, 1e5);
}

int run_gyro_table(const GyroArgs& a, std::ostream& out, std::ostream& err) {
  validate(a);
  const TablePlan plan = load_table_plan(a.plan);
  const std::vector<std::size_t> run_of_log = match_logs(plan, a.logs, a.plan);
  std::optional<Geodetic> site = resolve_site(a.site);
  calib::GyroTableOptions o;
  std::optional<LoadedCalibration> accel;
  if (!a.accel_calibration.empty()) {
    accel = load_calibration(a.accel_calibration);
    if (!accel->accelerometer) throw InputError(a.accel_calibration, 0, 0, "--accel-calibration needs an accelerometer calibration");
    o.accel = accel->model;
    const double g = 9.80665;  // tilt from a bias is bias / g; counts: bias σ over the nominal sensitivity
    const double bias_tilt = accel->bias_sigma.norm() / std::sqrt(3.0) / accel->model.sensitivity / g;
    o.accel_axis_sigma_rad = std::sqrt(std::pow(accel->misalignment_sigma_rms, 2) + std::pow(bias_tilt, 2) +
                                       accel->scale_factor_sigma.squaredNorm() / 3.0);
  }
  std::vector<calib::GyroRun> runs(plan.runs.size());
  std::vector<std::string> log_of_run(plan.runs.size());
  bool counts = false;
  bool nominal_from_data = false;
  GyroNominal first_nominal;
  nlohmann::json input_checks = nlohmann::json::object();
  for (std::size_t i = 0; i < a.logs.size(); ++i) {
    InputArgs in_args = a.input;
    in_args.log = a.logs[i];
    const ResolvedInput in = resolve_input(in_args);
    const ImuLog log = read_imu_log(a.logs[i], in.read);
    if (!site) site = log.site;
    input_checks[a.logs[i]] = check_input_units(log, in_args, in, site, err);
    if (!log.has_gyro()) throw InputError(a.logs[i], 0, 0, "no gyro triad in this log");
    const TablePlanRun& planned = plan.runs[run_of_log[i]];
    const GyroNominal nominal = i == 0 || !nominal_from_data ? gyro_nominal(log, in, a.logs[i], &planned.run, &err) : first_nominal;
    if (i == 0) {
      first_nominal = nominal;
      nominal_from_data = nominal.from_data;  // one unit, one nominal scale: every run uses the first run's
    }
    counts = nominal.counts;
    o.sensitivity = nominal.sensitivity;
    o.initial_bias = nominal.offset;
    if (accel && accel->counts_input != (log.accel_signal == Signal::kCounts))
      throw InputError(a.accel_calibration, 0, 0, "the accelerometer calibration and the log's accelerometer units differ");
    const TablePlanRun& pr = plan.runs[run_of_log[i]];
    calib::GyroRun& run = runs[run_of_log[i]];
    run.name = pr.name;
    run.plan = pr.run;
    rotation_table::SegmentationOptions so;
    so.sensitivity = o.sensitivity;
    if (a.guard_s) so.guard_s = *a.guard_s;
    run.segmentation = rotation_table::segment_run(log, pr.run, so);
    if (!run.segmentation.mismatches.empty()) {
      std::string why = "the log does not match run '" + pr.name + "' of " + a.plan + ":";
      for (const auto& m : run.segmentation.mismatches) why += "\n  " + m;
      throw InputError(a.logs[i], 0, 0, why);
    }
    log_of_run[run_of_log[i]] = a.logs[i];
  }
  if (!site) throw InputError("give --lat and --height: the Earth rate seen at rest depends on the latitude");
  o.site = *site;
  o.estimate_azimuth = !plan.azimuth_known;
  o.robust = a.robust;
  const calib::GyroCalibration g = calib::calibrate_gyro_table(runs, o);
  if (!g.status.usable()) throw InsufficientDataError(g.status.message);

  nlohmann::json j = gyro_table_json(g, runs, log_of_run, o, counts);
  std::vector<std::filesystem::path> inputs(a.logs.begin(), a.logs.end());
  inputs.emplace_back(a.plan);
  for (const std::string* f : {&a.accel_calibration, &a.input.profile})
    if (!f->empty()) inputs.emplace_back(*f);
  nlohmann::json options = input_options_json(a.input, a.site);
  options.update({{"plan", a.plan}, {"logs", a.logs}, {"accel_calibration", a.accel_calibration}, {"robust", a.robust}});
  if (a.guard_s) options["guard_s"] = *a.guard_s;
  j["provenance"] = provenance("calibrate gyro", inputs, options);
  j["input_checks"] = input_checks;
  if (counts)
    j["nominal_sensitivity_source"] = nominal_from_data ? "from the data (the first run's fastest plateau; no --profile): scale factors are relative to it"
                                                        : "profile";
  std::filesystem::create_directories(a.out_dir);
  write_json(std::filesystem::path(a.out_dir) / "gyro_calibration.json", j);
  print_gyro_summary(out, g, runs, counts);
  out << "wrote " << (std::filesystem::path(a.out_dir) / "gyro_calibration.json").string() << '\n';
  return kExitOk;
}

int run_gyro_poses(const GyroArgs& a, std::ostream& out, std::ostream& err) {
  validate(a);
  if (a.logs.size() != 1) throw InputError("without --plan, give one log (and --accel-log for a separate accelerometer file)");
  if (a.accel_calibration.empty())
    throw InputError("without a table the gravity direction is the reference: give --accel-calibration (inswb calibrate accel first)");
  const LoadedCalibration accel = load_calibration(a.accel_calibration);
  if (!accel.accelerometer) throw InputError(a.accel_calibration, 0, 0, "--accel-calibration needs an accelerometer calibration");
  InputArgs in_args = a.input;
  in_args.log = a.logs.front();
  const ResolvedInput in = resolve_input(in_args);
  ImuLog log = read_imu_log(a.logs.front(), in.read);
  if (!a.accel_log.empty()) {
    InputArgs acc_args = a.input;
    acc_args.log = a.accel_log;
    acc_args.columns = a.accel_columns;
    const ResolvedInput acc_in = resolve_input(acc_args);
    log = merge_triads(log, read_imu_log(a.accel_log, acc_in.read));
  }
  if (!log.has_gyro() || !log.has_accel()) throw InputError(log.source, 0, 0, "needs both triads (use --accel-log for a separate accelerometer file)");
  if (accel.counts_input != (log.accel_signal == Signal::kCounts))
    throw InputError(a.accel_calibration, 0, 0, "the accelerometer calibration and the log's accelerometer units differ");
  std::optional<Geodetic> site = resolve_site(a.site);
  if (!site) site = log.site;
  if (!site) throw InputError("give --lat: the Earth rate's vertical part is taken out of the initial rest");
  const nlohmann::json input_checks = check_input_units(log, in_args, in, site, err);
  calib::GyroPosesOptions o;
  o.accel = accel.model;
  o.lat_rad = site->lat_rad;
  o.robust = a.robust;
  if (a.min_initial_rest_s) o.min_initial_rest_s = *a.min_initial_rest_s;
  calib::StaticDetectionOptions d;
  if (a.min_rest_s) d.min_duration_s = *a.min_rest_s;
  const calib::StaticDetection det = calib::detect_static(log, a.threshold.value_or(8.0), d);
  GyroNominal nominal;
  if (log.gyro_signal == Signal::kCounts && (!in.profile || in.profile->gyro.output != Signal::kCounts)) {
    const std::optional<double> n = calib::gyro_nominal_from_poses(log, det.intervals, accel.model);
    if (!n) throw InsufficientDataError(a.logs.front() + ": raw gyro counts without a --profile, and fewer than two motions turn gravity by 20 deg or more: the scale cannot come from the data");
    nominal.counts = true;
    nominal.sensitivity = *n;
    nominal.from_data = true;
    err << "inswb: raw gyro counts without a profile: nominal sensitivity " << *n << " counts/(rad/s) from the rotations between poses\n";
  } else {
    nominal = gyro_nominal(log, in, a.logs.front());
  }
  const bool counts = nominal.counts;
  o.sensitivity = nominal.sensitivity;
  calib::GyroPoseCalibration g = calib::calibrate_gyro_poses(log, det.intervals, o);
  if (nominal.from_data && g.status.usable()) {
    // The data's nominal is only a start (hand-made motions turn further than gravity shows): the
    // fit found N (1 + S). Re-anchor N at the mean fitted scale, so the scale factors read as the
    // axes' spread around it; N (1 + S) per axis, the bias and M are unchanged.
    const double m = (Eigen::Vector3d::Ones() + g.model.scale_factor).mean();
    g.model.sensitivity *= m;
    g.model.scale_factor = (Eigen::Vector3d::Ones() + g.model.scale_factor) / m - Eigen::Vector3d::Ones();
    for (int i = 3; i < 6; ++i) {
      g.covariance.row(i) /= m;
      g.covariance.col(i) /= m;
      g.sigma[i] /= m;
    }
    err << "inswb: nominal re-anchored at the fitted mean scale: " << g.model.sensitivity << " counts/(rad/s)\n";
  }
  if (!g.status.usable()) throw InsufficientDataError(g.status.message);

  nlohmann::json j = gyro_model_json(g.model, g.covariance, counts);
  nlohmann::json motions = nlohmann::json::array();
  for (const auto& m : g.motions) {
    motions.push_back({{"from_pose", m.from}, {"to_pose", m.to}, {"t_begin_s", det.intervals[m.from].t_end_s}, {"t_end_s", det.intervals[m.to].t_begin_s},
                       {"gravity_turned_deg", units::rad_to_deg(m.rotation_rad)}, {"residual_rad", m.residual_rad},
                       {"residual_before_rad", m.before_rad}, {"sigma_rad", m.sigma_rad}});
  }
  j.update({{"method", "static poses: rotations between them integrated and matched to the change of the gravity direction (imu_tk style)"},
            {"initial_rest_s", g.initial_rest_s},
            {"earth_rate_vertical_removed_rad_s", g.earth_rate_removed_rad_s},
            {"residual_rms_rad", g.residual_rms_rad},
            {"residual_rms_before_rad", g.residual_rms_before_rad},
            {"reduced_chi2", g.reduced_chi2},
            {"condition_number", g.condition_number},
            {"poses", det.intervals.size()},
            {"segments_used", motions},
            {"solver", g.solver}});
  std::vector<std::filesystem::path> inputs = {a.logs.front(), a.accel_calibration};
  for (const std::string* f : {&a.accel_log, &a.input.profile})
    if (!f->empty()) inputs.emplace_back(*f);
  nlohmann::json options = input_options_json(in_args, a.site);
  options.update({{"accel_calibration", a.accel_calibration}, {"accel_log", a.accel_log}, {"accel_columns", a.accel_columns}, {"robust", a.robust},
                  {"threshold", a.threshold.value_or(8.0)}, {"min_initial_rest_s", o.min_initial_rest_s}});
  if (a.min_rest_s) options["min_rest_s"] = *a.min_rest_s;
  j["provenance"] = provenance("calibrate gyro", inputs, options);
  j["input_checks"] = input_checks;
  if (counts)
    j["nominal_sensitivity_source"] = nominal.from_data ? "from the data (rotations between poses; no --profile): scale factors are relative to it" : "profile";
  std::filesystem::create_directories(a.out_dir);
  write_json(std::filesystem::path(a.out_dir) / "gyro_calibration.json", j);
  char b[256];
  std::snprintf(b, sizeof b, "calibrate gyro: %zu static poses (initial rest %.1f s), %zu motions\n", det.intervals.size(), g.initial_rest_s, g.motions.size());
  out << b;
  print_gyro_model(out, g.model, g.sigma, counts);
  std::snprintf(b, sizeof b, "  gravity direction after each motion: rms %.3f deg before, %.3f deg after calibration\n", units::rad_to_deg(g.residual_rms_before_rad),
                units::rad_to_deg(g.residual_rms_rad));
  out << b;
  out << "wrote " << (std::filesystem::path(a.out_dir) / "gyro_calibration.json").string() << '\n';
  return kExitOk;
}

}  // namespace inswb::app::detail
