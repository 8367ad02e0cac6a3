// `inswb align LOG --lat DEG --height M [--calibration F]... [--noise noise.json] [--reference REF.csv]
// -o DIR`: the static alignment of the paper (§2.3–2.4) with alignment.json, alignment.csv and
// preprocessing.csv (DESIGN), all three or none.
#include <inswb/align/feasibility.hpp>
#include <inswb/align/noise_estimate.hpp>
#include <inswb/align/pipeline.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/reference_io.hpp>
#include <inswb/devices/units.hpp>

#include <cmath>
#include <memory>
#include <ostream>

#include "align_model.hpp"
#include "align_output.hpp"
#include "commands.hpp"
#include "input_options.hpp"

namespace inswb::app::detail {
namespace {

struct AlignArgs {
  InputArgs input;
  SiteArgs site;
  std::vector<std::string> calibrations;
  std::string noise, reference, out_dir, grade, method = "auto", window = "blackman", outlier_rule = "auto";
  double coarse_window_s = 10.0, coarse_threshold_deg = 0.1, coarse_duration_s = 0.0, inertial_duration_s = 0.0;
  double cutoff_hz = 5.0, fine_duration_s = 0.0, update_rate_hz = 10.0, zupt_sigma_mps = 1e-3;
  long long taps = 601;
  bool no_outliers = false, force_heading = false;
};

align::AlignmentOptions options_of(const AlignArgs& a) {
  align::AlignmentOptions o;
  if (a.method == "auto") o.method = align::CoarseMethod::kAuto;
  else if (a.method == "analytic") o.method = align::CoarseMethod::kAnalytic;
  else if (a.method == "inertial") o.method = align::CoarseMethod::kInertial;
  else throw InputError("--method '" + a.method + "' is not one of: auto, analytic, inertial");
  if (a.outlier_rule == "auto") o.outlier_rule = align::OutlierRule::kAuto;
  else if (a.outlier_rule == "global") o.outlier_rule = align::OutlierRule::kGlobal;
  else if (a.outlier_rule == "local") o.outlier_rule = align::OutlierRule::kLocal;
  else if (a.outlier_rule == "none") o.outlier_rule = align::OutlierRule::kNone;
  else throw InputError("--outlier-rule '" + a.outlier_rule + "' is not one of: auto, global, local, none");
  if (a.window == "blackman") o.window = align::Window::kBlackman;
  else if (a.window == "hamming") o.window = align::Window::kHamming;
  else throw InputError("--window '" + a.window + "' is not one of: blackman, hamming");
  for (const double v : {a.coarse_window_s, a.coarse_threshold_deg, a.coarse_duration_s, a.inertial_duration_s, a.cutoff_hz,
                         a.fine_duration_s, a.update_rate_hz, a.zupt_sigma_mps})
    if (!std::isfinite(v)) throw InputError("numeric options must be finite numbers");
  if (a.inertial_duration_s < 0.0) throw InputError("--inertial-duration must not be negative");
  if (!(a.coarse_window_s > 0.0)) throw InputError("--coarse-window must be positive");
  if (!(a.coarse_threshold_deg > 0.0)) throw InputError("--coarse-threshold must be positive");
  if (a.coarse_duration_s < 0.0 || a.fine_duration_s < 0.0) throw InputError("durations must not be negative");
  if (!(a.update_rate_hz > 0.0 && a.update_rate_hz <= 100.0)) throw InputError("--update-rate must lie in (0, 100] Hz");
  if (!(a.zupt_sigma_mps > 0.0)) throw InputError("--zupt-sigma must be positive");
  if (a.cutoff_hz < 0.0) throw InputError("--cutoff must not be negative (0: no low-pass)");
  if (a.taps < 3 || a.taps > 100001 || a.taps % 2 == 0) throw InputError("--taps must be odd and lie in 3..100001");
  o.remove_outliers = !a.no_outliers;
  o.cutoff_hz = a.cutoff_hz;
  o.taps = static_cast<std::size_t>(a.taps);
  o.coarse.window_s = a.coarse_window_s;
  o.coarse.threshold_rad = units::deg_to_rad(a.coarse_threshold_deg);
  o.coarse.fixed_duration_s = a.coarse_duration_s;
  o.inertial_duration_s = a.inertial_duration_s;
  o.fine.update_rate_hz = a.update_rate_hz;
  o.fine.zupt_sigma_mps = a.zupt_sigma_mps;
  o.fine_duration_s = a.fine_duration_s;
  return o;
}

Geodetic site_of(const AlignArgs& a, const ImuLog& log) {
  if (const std::optional<Geodetic> s = resolve_site(a.site)) return *s;
  if (log.site) return *log.site;
  throw InputError("give the site: --lat DEG [--height M] (the log carries none)");
}

nlohmann::json options_json(const AlignArgs& a) {
  nlohmann::json o = input_options_json(a.input, a.site);
  o.update({{"calibration", a.calibrations}, {"noise", a.noise}, {"reference", a.reference}, {"method", a.method},
            {"coarse_window_s", a.coarse_window_s}, {"coarse_threshold_deg", a.coarse_threshold_deg},
            {"coarse_duration_s", a.coarse_duration_s}, {"inertial_duration_s", a.inertial_duration_s}, {"cutoff_hz", a.cutoff_hz},
            {"taps", a.taps}, {"window", a.window}, {"outliers", !a.no_outliers}, {"outlier_rule", a.outlier_rule}, {"fine_duration_s", a.fine_duration_s},
            {"update_rate_hz", a.update_rate_hz}, {"zupt_sigma_mps", a.zupt_sigma_mps}, {"force_heading", a.force_heading},
            {"grade", a.grade}});
  return o;
}

align::Feasibility predict(const align::FineModel& m, const Geodetic& site, std::vector<double> times) {
  for (double& t : times) t = std::max(t, 1e-3);
  align::FeasibilityInput fi;
  fi.lat_rad = site.lat_rad;
  fi.g_mps2 = site_reference(site).g_mps2;
  fi.gyro_bias = m.gyro.bias_sigma;
  fi.arw = m.gyro.white;
  fi.accel_bias = m.accel.bias_sigma;
  fi.vrw = m.accel.white;
  return align::predict_alignment(fi, times);
}

int run(const AlignArgs& a, std::ostream& out, std::ostream& err) {
  const align::AlignmentOptions options = options_of(a);
  const ResolvedInput in = resolve_input(a.input);
  if (!a.grade.empty() && a.grade != "navigation" && a.grade != "tactical" && a.grade != "industrial" && a.grade != "consumer")
    throw InputError("--grade '" + a.grade + "' is not one of: navigation, tactical, industrial, consumer");
  ImuLog log = read_imu_log(a.input.log, in.read);
  if (!log.has_gyro() || !log.has_accel()) throw InputError(a.input.log, 0, 0, "alignment needs all six channels (gx..az)");
  const Geodetic site = site_of(a, log);
  // On the log as read, so that a unit option that turned rates into increments is named as such.
  const nlohmann::json input_checks = check_input_units(log, a.input, in, site, err);
  log = to_rates(log);
  ModelSources sources;
  sources.profile = in.profile;
  sources.grade = a.grade;
  sources.calibrations = apply_calibrations(log, a.calibrations);
  counts_to_nominal_si(log, in.profile);  // a triad no calibration covered
  if (!a.noise.empty()) sources.noise = load_noise_file(a.noise);
  const NoiseSpec spec = in.profile ? in.profile->spec : NoiseSpec{};
  const bool gyro_known = (sources.noise && sources.noise->gyro_white > 0.0) || spec.gyro_arw > 0.0;
  const bool accel_known = (sources.noise && sources.noise->accel_white > 0.0) || spec.accel_vrw > 0.0;
  if (!gyro_known || !accel_known) sources.log_noise = align::white_noise_from_log(log);  // only when nothing else gives it
  const ModelWithSources model_sources = fine_model_with_sources(sources);
  const align::FineModel& model = model_sources.model;
  std::optional<ReferenceAttitude> reference;
  if (!a.reference.empty()) reference = read_reference_attitude(a.reference);

  const double duration = static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9;
  const align::Feasibility whole = predict(model, site, {duration});
  if (!whole.heading_observable && !a.force_heading) {
    const bool default_grade = model_sources.gyro_bias_source.find("nothing else known") != std::string::npos;
    throw InsufficientDataError("heading is not observable: " + whole.reason +
                                (default_grade ? "; the gyro bias prior is the consumer grade's because nothing else was given "
                                                 "(give --grade, --profile, --noise or --calibration)"
                                               : "") +
                                " (--force-heading gives a result flagged heading_observable: false)");
  }

  align::AlignmentResult result;
  try {
    result = align::align_static(log, site, model, options);
  } catch (const std::invalid_argument& e) {
    throw InsufficientDataError(a.input.log + ": " + e.what());
  }
  std::vector<double> coarse_times;
  for (const auto& s : result.coarse.history) coarse_times.push_back(s.t_s);
  const align::Feasibility coarse_pred = predict(model, site, coarse_times);
  std::optional<ReferenceEvaluation> evaluation;
  if (reference) {
    evaluation = evaluate(result, static_cast<double>(log.t_ns.front()) * 1e-9, *reference);
    if (evaluation->fine.samples == 0)
      throw InputError(a.reference, 0, 0, "the reference does not overlap the log's time span (times are in the log's clock)");
  }
  const AlignmentReportInputs report{result, options, coarse_pred, whole, whole.heading_observable, evaluation, model_source_summary(model_sources)};

  nlohmann::json j = alignment_json(report);
  j["input_checks"] = input_checks;
  j["model_sources"] = {{"gyro_white", model_sources.gyro_white_source}, {"accel_white", model_sources.accel_white_source},
                        {"gyro_bias_prior", model_sources.gyro_bias_source}, {"accel_bias_prior", model_sources.accel_bias_source},
                        {"gyro_white_rad_s_rthz", model.gyro.white}, {"accel_white_mps2_rthz", model.accel.white},
                        {"gyro_bias_sigma_rad_s", model.gyro.bias_sigma}, {"accel_bias_sigma_mps2", model.accel.bias_sigma}};
  std::vector<std::filesystem::path> inputs = {a.input.log};
  for (const auto& c : a.calibrations) inputs.emplace_back(c);
  for (const std::string* f : {&a.noise, &a.reference, &a.input.profile})
    if (!f->empty()) inputs.emplace_back(*f);
  j["provenance"] = provenance("align", inputs, options_json(a));
  std::string header = std::string("# inswb ") + version() + " align\n";
  for (const auto& f : j["provenance"]["inputs"])
    header += "# input " + f["path"].get<std::string>() + " sha256 " + (f["sha256"].is_string() ? f["sha256"].get<std::string>() : std::string("(stream, not hashed)")) + "\n";
  const std::filesystem::path dir(a.out_dir);
  std::filesystem::create_directories(dir);
  {  // all three files or none
    AtomicFile json_file(dir / "alignment.json"), csv(dir / "alignment.csv"), pre(dir / "preprocessing.csv");
    json_file.stream() << dump_json(j) << '\n';
    csv.stream() << header << alignment_csv(report);
    pre.stream() << header << preprocessing_csv(result);
    commit_all({&json_file, &csv, &pre});
  }
  print_alignment_summary(out, report);
  out << "model: " << model_source_summary(model_sources) << '\n';
  out << "wrote " << (dir / "alignment.json").string() << ", alignment.csv, preprocessing.csv\n";
  return kExitOk;
}

}  // namespace

Runner add_align_command(CLI::App& app) {
  auto a = std::make_shared<AlignArgs>();
  CLI::App* cmd = app.add_subcommand("align", "static initial alignment: outliers, sinc low-pass, coarse with automatic stop, 21-state EKF");
  add_input_options(*cmd, a->input);
  add_force_option(*cmd, a->input);
  add_site_options(*cmd, a->site);
  cmd->add_option("--calibration", a->calibrations, "accel_calibration.json and/or gyro_calibration.json (applied to the raw data first)");
  cmd->add_option("--grade", a->grade, "navigation|tactical|industrial|consumer: typical bias priors when no calibration or profile gives them");
  cmd->add_option("--noise", a->noise, "noise.json of `inswb allan` (else the profile's spec sheet)");
  cmd->add_option("--reference", a->reference, "reference attitude CSV t,roll,pitch,yaw [s, deg]");
  cmd->add_option("-o,--output", a->out_dir, "output folder (alignment.json, alignment.csv, preprocessing.csv)")->required();
  cmd->add_option("--method", a->method, "coarse method: auto (default: by the disturbance check), analytic, inertial");
  cmd->add_option("--coarse-window", a->coarse_window_s, "sliding window of the stop rule [s] (default 10)");
  cmd->add_option("--coarse-threshold", a->coarse_threshold_deg, "yaw standard deviation that stops the coarse stage [deg] (default 0.1)");
  cmd->add_option("--coarse-duration", a->coarse_duration_s, "fixed coarse duration [s] instead of the rule");
  cmd->add_option("--inertial-duration", a->inertial_duration_s, "averaging of the inertial-frame coarse method [s] (default: 90 % of the log)");
  cmd->add_option("--outlier-rule", a->outlier_rule, "auto (default: global 3-sigma on a quiet base, none on a disturbed one), global, local (running median), none");
  cmd->add_option("--cutoff", a->cutoff_hz, "sinc low-pass cutoff [Hz] (default 5; 0: none)");
  cmd->add_option("--taps", a->taps, "sinc filter length, odd (default 601)");
  cmd->add_option("--window", a->window, "sinc window: blackman (default) or hamming");
  cmd->add_flag("--no-outliers", a->no_outliers, "skip the 3-sigma outlier removal");
  cmd->add_option("--fine-duration", a->fine_duration_s, "stop the EKF this long after the coarse stage [s] (default: end of log)");
  cmd->add_option("--update-rate", a->update_rate_hz, "EKF covariance and update rate [Hz] (default 10)");
  cmd->add_option("--zupt-sigma", a->zupt_sigma_mps, "zero-velocity measurement sigma [m/s] (default 0.001)");
  cmd->add_flag("--force-heading", a->force_heading, "give a heading even where it is not observable (flagged)");
  return [a](std::ostream& out, std::ostream& err) { return run(*a, out, err); };
}

}  // namespace inswb::app::detail
