#include <charconv>
#include <cmath>
#include <cstdio>
#include <inswb/app/align_output.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>
#include <ostream>

namespace inswb::app {
namespace {

using nlohmann::json;
using units::deg_to_rad;
using units::rad_to_deg;

double heading_deg(double yaw_rad) { return rad_to_deg(wrap_two_pi(yaw_rad)); }

// A heading is reported where it is observable, or forced (flagged).
bool heading_given(const align::StaticAlignment& run) { return run.heading_observable || run.heading_forced; }

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

json euler_json(const EulerZyx& e) {
  return {{"roll_deg", rad_to_deg(e.roll_rad)},
          {"pitch_deg", rad_to_deg(e.pitch_rad)},
          {"yaw_deg", heading_deg(e.yaw_rad)}};
}

json stats_json(const align::AttitudeErrors& e) {
  const auto one = [](const align::AngleStats& s) {
    return json{{"mean", rad_to_deg(s.mean_rad)},
                {"max", rad_to_deg(s.max_rad)},
                {"std", rad_to_deg(s.std_rad)},
                {"rmse", rad_to_deg(s.rmse_rad)}};
  };
  return {{"unit", "deg"}, {"samples", e.samples}, {"roll", one(e.roll)}, {"pitch", one(e.pitch)}, {"yaw", one(e.yaw)}};
}

}  // namespace

json alignment_json(const AlignmentReportInputs& in) {
  const align::AlignmentResult& r = in.run.result;
  const align::FineResult& f = r.fine;
  json j = {{"schema_version", 1}};
  const bool heading = heading_given(in.run);
  const Eigen::Vector3d& sigma = in.run.sigma_rad;
  j.update(euler_json(f.euler_nb));
  j["sigma_deg"] = {{"roll", rad_to_deg(sigma.x())}, {"pitch", rad_to_deg(sigma.y())}, {"yaw", rad_to_deg(sigma.z())}};
  if (!heading) j["yaw_deg"] = j["sigma_deg"]["yaw"] = nullptr;  // levelled: no heading, not a guess
  // C_b_n holds the heading in its first two rows: only the down row (the levelling) stands alone.
  j["C_b_n"] = heading ? json_mat(f.C_b_n) : json();
  j["down_b"] = json_vec(Eigen::Vector3d(f.C_b_n.row(2).transpose()));
  j["method"] = std::string(align::method_name(r.method)) +
                (f.level_only ? " coarse + 21-state EKF levelling (ZUPT; no ECERU: the gyros cannot find north)"
                              : " coarse + 21-state EKF (ZUPT, ECERU)");
  j["status"] = in.run.status == align::AlignmentStatus::kLevelled ? "levelled" : "ok";
  j["heading_observable"] = in.run.heading_observable;
  j["heading_forced"] = in.run.heading_forced;
  if (in.run.status == align::AlignmentStatus::kLevelled) j["heading_unobservable_message"] = in.run.message;
  const align::Feasibility& p = in.run.final_prediction;
  j["predicted_sigma_deg"] = {{"roll", rad_to_deg(p.level_sigma_rad.back())},
                              {"pitch", rad_to_deg(p.level_sigma_rad.back())},
                              {"yaw", rad_to_deg(p.heading_sigma_rad.back())},
                              {"at_s", p.time_s.back()},
                              {"heading_bias_floor", rad_to_deg(p.heading_bias_floor_rad)},
                              {"crossover_s", p.crossover_s}};
  if (!p.reason.empty()) j["heading_unobservable_reason"] = p.reason;
  json coarse = euler_json(r.coarse_used.euler_nb);
  coarse.update({{"stop_time_s", r.coarse_end_s},
                 {"window_s", in.options.coarse.window_s},
                 {"threshold_deg", rad_to_deg(in.options.coarse.threshold_rad)},
                 {"fixed_duration_s", in.options.coarse.fixed_duration_s},
                 {"stopped_by_rule", r.coarse.stopped_by_rule},
                 {"method", align::method_name(r.method)},
                 {"rule_time_s", r.coarse.stop_time_s}});
  if (r.disturbance) {
    coarse["disturbance"] = {{"disturbed", r.disturbance->disturbed},
                             {"gyro_ratio", r.disturbance->gyro_ratio},
                             {"accel_ratio", r.disturbance->accel_ratio},
                             {"summary", r.disturbance->summary}};
  }
  if (r.inertial) coarse["inertial_fit_residual"] = r.inertial->fit_residual;
  j["coarse"] = coarse;
  json unobs = json::object();
  for (const auto& s : f.unobservable)
    unobs[s.name] = {{"prior_sigma", s.prior_sigma}, {"posterior_sigma", s.posterior_sigma}};
  const align::FineConsistency& c = f.consistency;
  const align::DataGyroBias& d = r.gyro_bias_start;
  j["fine"] = {{"consistency",
                {{"ok", c.ok},
                 {"nis_window_updates", c.window_updates},
                 {"worst_window_nis", c.worst_window_nis},
                 {"window_nis_limit", c.window_nis_limit},
                 {"worst_state_sigmas", c.worst_state_sigmas},
                 {"worst_state", c.worst_state},
                 {"level_change_deg", rad_to_deg(c.level_change_rad)},
                 {"level_change_limit_deg", rad_to_deg(c.level_change_limit_rad)}}},
               {"gyro_bias_start",
                {{"from_data", d.used},
                 {"prior_violated", d.prior_violated},
                 {"bias", json_vec(d.used ? d.bias : Eigen::Vector3d::Zero())},
                 {"sigma", r.model_used.gyro.bias_sigma},
                 {"data_bias", json_vec(d.bias)},
                 {"data_sigma", d.sigma}}},
               {"duration_s", f.duration_s},
               {"updates", f.updates},
               {"gyro_bias", json_vec(f.gyro_bias)},
               {"gyro_bias_sigma", json_vec(f.gyro_bias_sigma)},
               {"accel_bias", json_vec(f.accel_bias)},
               {"accel_bias_sigma", json_vec(f.accel_bias_sigma)},
               {"gyro_scale_factor", json_vec(f.gyro_scale)},
               {"accel_scale_factor", json_vec(f.accel_scale)},
               {"velocity_n", json_vec(f.velocity_n)},
               {"unobservable", unobs},
               {"model", in.run.model.summary()}};
  json removed = json::object();
  for (int c = 0; c < kChannelCount; ++c) removed[channel_name(static_cast<Channel>(c))] = r.outliers.removed[c];
  j["preprocessing"] = {{"outliers_removed", removed},
                        {"samples_replaced", r.outliers.samples.size()},
                        {"outlier_rule", r.outlier_rule == align::OutlierRule::kLocal  ? "running_median"
                                         : r.outlier_rule == align::OutlierRule::kNone ? "none"
                                                                                       : "global"},
                        {"outlier_k_sigma", in.options.remove_outliers ? in.options.outliers.k_sigma : 0.0},
                        {"cutoff_hz", r.cutoff_hz},
                        {"taps", r.taps},
                        {"filter_note", r.filter_note},
                        {"window", in.options.window == align::Window::kBlackman ? "blackman" : "hamming"}};
  if (in.run.evaluation) {
    const align::ReferenceEvaluation& e = *in.run.evaluation;
    json fin = {{"unit", "deg"},
                {"roll", rad_to_deg(e.final_error.roll_rad)},
                {"pitch", rad_to_deg(e.final_error.pitch_rad)},
                {"yaw", rad_to_deg(e.final_error.yaw_rad)}};
    j["errors_vs_reference"] = {{"coarse", stats_json(e.coarse)}, {"fine", stats_json(e.fine)}, {"final", fin}};
  }
  return j;
}

namespace {

Eigen::Vector3d vec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

std::optional<double> angle_rad(const json& deg) {
  if (deg.is_null()) return std::nullopt;
  return deg_to_rad(deg.get<double>());
}

}  // namespace

AlignmentRecord load_alignment(const std::filesystem::path& path) {
  const json j = read_json_file(path);
  try {
    if (j.at("schema_version").get<int>() != 1) throw InputError(path.string(), 0, 0, "schema_version must be 1");
    AlignmentRecord r;
    r.status = j.value("status", std::string("ok"));
    const json& sigma = j.at("sigma_deg");
    r.roll_rad = deg_to_rad(j.at("roll_deg").get<double>());
    r.pitch_rad = deg_to_rad(j.at("pitch_deg").get<double>());
    r.roll_sigma_rad = deg_to_rad(sigma.at("roll").get<double>());
    r.pitch_sigma_rad = deg_to_rad(sigma.at("pitch").get<double>());
    r.yaw_rad = angle_rad(j.at("yaw_deg"));
    if (r.yaw_rad) r.yaw_sigma_rad = angle_rad(sigma.at("yaw"));
    const json& fine = j.at("fine");
    r.gyro_bias_rad_s = vec3(fine.at("gyro_bias"));
    r.gyro_bias_sigma_rad_s = vec3(fine.at("gyro_bias_sigma"));
    return r;
  } catch (const json::exception& e) {
    throw InputError(path.string(), 0, 0, std::string("not an inswb alignment.json: ") + e.what());
  }
}

std::string alignment_csv(const AlignmentReportInputs& in) {
  const align::AlignmentResult& r = in.run.result;
  std::string s =
      "t_s,coarse_roll_deg,coarse_pitch_deg,coarse_yaw_deg,coarse_roll_sigma_deg,coarse_pitch_sigma_deg,coarse_yaw_"
      "sigma_deg,"
      "yaw_window_std_deg,fine_roll_deg,fine_pitch_deg,fine_yaw_deg,fine_roll_sigma_deg,fine_pitch_sigma_deg,fine_yaw_"
      "sigma_deg";
  const bool ref = in.run.evaluation.has_value();
  if (ref) s += ",roll_error_deg,pitch_error_deg,yaw_error_deg";
  s += '\n';
  const auto errors = [&](const EulerZyx& e) {
    return "," + num(rad_to_deg(e.roll_rad)) + "," + num(rad_to_deg(e.pitch_rad)) + "," + num(rad_to_deg(e.yaw_rad));
  };
  for (std::size_t k = 0; k < r.coarse.history.size(); ++k) {
    const align::CoarseSample& c = r.coarse.history[k];
    const double level = in.run.coarse_prediction.level_sigma_rad[k],
                 head = in.run.coarse_prediction.heading_sigma_rad[k];
    s += num(c.t_s) + "," + num(rad_to_deg(c.euler_nb.roll_rad)) + "," + num(rad_to_deg(c.euler_nb.pitch_rad)) + "," +
         num(heading_deg(c.euler_nb.yaw_rad)) + "," + num(rad_to_deg(level)) + "," + num(rad_to_deg(level)) + "," +
         num(rad_to_deg(head)) + "," + (c.yaw_window_std_rad >= 0.0 ? num(rad_to_deg(c.yaw_window_std_rad)) : "") +
         ",,,,,,";
    if (ref) s += errors(in.run.evaluation->coarse_errors[k]);
    s += '\n';
  }
  for (std::size_t k = 0; k < r.fine.history.size(); ++k) {
    const align::FineSample& f = r.fine.history[k];
    const bool yaw = heading_given(in.run);
    s += num(f.t_s) + ",,,,,,,," + num(rad_to_deg(f.euler_nb.roll_rad)) + "," + num(rad_to_deg(f.euler_nb.pitch_rad)) +
         "," + (yaw ? num(heading_deg(f.euler_nb.yaw_rad)) : "") + "," + num(rad_to_deg(f.euler_sigma_rad.x())) + "," +
         num(rad_to_deg(f.euler_sigma_rad.y())) + "," + (yaw ? num(rad_to_deg(f.euler_sigma_rad.z())) : "");
    if (ref) s += errors(in.run.evaluation->fine_errors[k]);
    s += '\n';
  }
  return s;
}

std::string preprocessing_csv(const align::AlignmentResult& r) {
  std::string s = "t_s";
  for (const char* stage : {"raw", "cleaned", "lowpassed"})
    for (int c = 0; c < kChannelCount; ++c) s += std::string(",") + channel_name(static_cast<Channel>(c)) + "_" + stage;
  s += '\n';
  const align::PreprocessTrace& t = r.trace;
  for (std::size_t k = 0; k < t.t_s.size(); ++k) {
    s += num(t.t_s[k]);
    for (const auto* stage : {&t.raw, &t.cleaned, &t.lowpassed})
      for (int c = 0; c < kChannelCount; ++c) s += "," + num((*stage)[c][k]);
    s += '\n';
  }
  return s;
}

void print_alignment_summary(std::ostream& out, const AlignmentReportInputs& in) {
  const align::AlignmentResult& r = in.run.result;
  const align::FineResult& f = r.fine;
  char b[256];
  if (r.disturbance) out << r.disturbance->summary << '\n';
  std::size_t removed = 0;
  for (std::size_t n : r.outliers.removed) removed += n;
  if (r.outlier_rule == align::OutlierRule::kNone) {
    out << "preprocessing: no outlier removal"
        << (r.method == align::CoarseMethod::kInertial
                ? " (disturbed base: it would cut real motion out of the strapdown integration)"
                : "")
        << '\n';
  } else {
    std::snprintf(b, sizeof b, "preprocessing: %zu outlier values replaced in %zu samples (%s rule)\n", removed,
                  r.outliers.samples.size(),
                  r.outlier_rule == align::OutlierRule::kLocal ? "running-median" : "global 3-sigma");
    out << b;
  }
  const char* how = r.method == align::CoarseMethod::kInertial ? "inertial-frame fit up to"
                    : r.coarse.stopped_by_rule                 ? "stopped by the rule at"
                                                               : "rule did not fire, handed over at";
  std::snprintf(b, sizeof b, "coarse (%s): %s %.1f s: roll %.4f  pitch %.4f  yaw %.4f deg\n",
                align::method_name(r.method), how, r.coarse_end_s, rad_to_deg(r.coarse_used.euler_nb.roll_rad),
                rad_to_deg(r.coarse_used.euler_nb.pitch_rad), heading_deg(r.coarse_used.euler_nb.yaw_rad));
  out << b;
  if (!r.filter_note.empty()) out << "low-pass: " << r.filter_note << '\n';
  if (r.gyro_bias_start.used) {
    const Eigen::Vector3d g = r.gyro_bias_start.bias;
    std::snprintf(b, sizeof b,
                  "gyro bias from the coarse means: %.4g %.4g %.4g deg/s (+- %.3g deg/h: the Earth rate the heading "
                  "cannot place)%s\n",
                  units::rad_to_deg(g.x()), units::rad_to_deg(g.y()), units::rad_to_deg(g.z()),
                  units::rad_s_to_deg_h(r.gyro_bias_start.sigma),
                  r.gyro_bias_start.prior_violated ? "; far beyond the prior" : "");
    out << b;
  }
  const Eigen::Vector3d& sg = in.run.sigma_rad;
  if (heading_given(in.run)) {
    std::snprintf(b, sizeof b,
                  "fine (EKF, %.1f s): roll %.4f +- %.4f  pitch %.4f +- %.4f  yaw %.4f +- %.4f deg (1 sigma)%s\n",
                  f.duration_s, rad_to_deg(f.euler_nb.roll_rad), rad_to_deg(sg.x()), rad_to_deg(f.euler_nb.pitch_rad),
                  rad_to_deg(sg.y()), heading_deg(f.euler_nb.yaw_rad), rad_to_deg(sg.z()),
                  in.run.heading_observable ? "" : "  [heading NOT observable: forced]");
  } else {
    std::snprintf(b, sizeof b, "fine (EKF, %.1f s): roll %.4f +- %.4f  pitch %.4f +- %.4f deg (1 sigma); no heading\n",
                  f.duration_s, rad_to_deg(f.euler_nb.roll_rad), rad_to_deg(sg.x()), rad_to_deg(f.euler_nb.pitch_rad),
                  rad_to_deg(sg.y()));
  }
  out << b;
  if (in.run.status == align::AlignmentStatus::kLevelled) out << "levelled; " << in.run.message << '\n';
  const align::Feasibility& p = in.run.final_prediction;
  std::snprintf(b, sizeof b, "predicted (textbook limits): level %.4f, heading %.4f deg; heading floor %.4f deg%s\n",
                rad_to_deg(p.level_sigma_rad.back()), rad_to_deg(p.heading_sigma_rad.back()),
                rad_to_deg(p.heading_bias_floor_rad), in.run.heading_observable ? "" : "  [heading NOT observable]");
  out << b;
  std::snprintf(b, sizeof b, "estimated biases: gyro %.3f %.3f %.3f deg/h, accel %.1f %.1f %.1f ug\n",
                units::rad_s_to_deg_h(f.gyro_bias.x()), units::rad_s_to_deg_h(f.gyro_bias.y()),
                units::rad_s_to_deg_h(f.gyro_bias.z()), units::mps2_to_ug(f.accel_bias.x()),
                units::mps2_to_ug(f.accel_bias.y()), units::mps2_to_ug(f.accel_bias.z()));
  out << b << "not observable on a static base (they keep their priors):";
  for (const auto& s : f.unobservable) {
    std::snprintf(b, sizeof b, " %s %.3g->%.3g", s.name, s.prior_sigma, s.posterior_sigma);
    out << b;
  }
  out << '\n';
  if (!in.run.evaluation) return;
  const align::ReferenceEvaluation& e = *in.run.evaluation;
  out << "errors against the reference [deg]     mean       max       std      rmse\n";
  const auto row = [&](const char* stage, const char* angle, const align::AngleStats& s) {
    std::snprintf(b, sizeof b, "  %-6s %-5s %25.4f %9.4f %9.4f %9.4f\n", stage, angle, rad_to_deg(s.mean_rad),
                  rad_to_deg(s.max_rad), rad_to_deg(s.std_rad), rad_to_deg(s.rmse_rad));
    out << b;
  };
  for (const auto* st : {&e.coarse, &e.fine}) {
    const char* name = st == &e.coarse ? "coarse" : "fine";
    row(name, "roll", st->roll);
    row(name, "pitch", st->pitch);
    row(name, "yaw", st->yaw);
  }
  std::snprintf(b, sizeof b, "  final: roll %.4f  pitch %.4f  yaw %.4f deg\n", rad_to_deg(e.final_error.roll_rad),
                rad_to_deg(e.final_error.pitch_rad), rad_to_deg(e.final_error.yaw_rad));
  out << b;
  out << "note: a constant offset between the IMU case and the reference (mounting boresight) shows as the mean with "
         "no std;\n"
         "      the std is what the alignment itself scatters\n";
  const Eigen::Vector3d sigma = r.fine.euler_sigma_rad;
  const double final_e[3] = {e.final_error.roll_rad, e.final_error.pitch_rad, e.final_error.yaw_rad};
  const char* names[3] = {"roll", "pitch", "yaw"};
  for (int a = 0; a < 3; ++a) {
    if (std::abs(final_e[a]) > 3.0 * sigma[a]) {
      std::snprintf(
          b, sizeof b,
          "note: the final %s error is %.1f reported sigma: a boresight, or sensor errors beyond the model's priors "
          "(calibrate, or give --noise / a profile with the bias repeatability)\n",
          names[a], std::abs(final_e[a]) / sigma[a]);
      out << b;
    }
  }
}

}  // namespace inswb::app
