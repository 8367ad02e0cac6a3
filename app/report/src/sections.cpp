// The report's sections after the verdict page, each from one result file (docs/report.md).
#include "sections.hpp"

#include <algorithm>
#include <cmath>

#include "text.hpp"

namespace inswb::report::detail {

using nlohmann::json;
using Rows = Document::Rows;

std::string term_text(const json& t, const std::string& name, bool gyro) {
  double k = 1.0;
  const char* unit = "";
  if (name == "white")
    k = gyro ? kRadToDeg * 60.0 : 60.0, unit = gyro ? "°/√h" : "(m/s)/√h";
  else if (name == "bias_instability")
    k = gyro ? kRadSToDegH : kMps2ToUg, unit = gyro ? "°/h" : "µg";
  else if (name == "random_walk")
    k = gyro ? kRadSToDegH * 60.0 : kMps2ToUg * 60.0, unit = gyro ? "°/h/√h" : "µg/√h";
  else if (name == "quantization")
    k = gyro ? kRadToArcsec : 1.0, unit = gyro ? "″" : "m/s";
  if (!t.value("identifiable", false)) return "< " + f("%.3g", num(t, "hi") * k) + " " + unit;
  return f("%.4g [%.4g, %.4g] ", num(t, "value") * k, num(t, "lo") * k, num(t, "hi") * k) + unit;
}

void noise_section(Document& pdf, const json& n) {
  pdf.heading("Characterization: Allan variance (IEEE Std 952 terms)");
  pdf.paragraph(f("%.0f Hz, %.0f s of static data; ", num(n, "sample_rate_hz"), num(n, "duration_s")) +
                n.value("statistic", std::string("oadev")) + " with χ² " + level_text(n) +
                " bounds (Greenhall–Riley EDF). Values [" + level_text(n) +
                " bounds]; '<' marks a term the data cannot resolve (an upper bound).");
  Rows rows;
  for (const auto& [axis, a] : n.at("axes").items()) {
    const bool gyro = axis.rfind("gyro", 0) == 0;
    const json& t = a.at("terms");
    rows.push_back({axis, term_text(t.at("white"), "white", gyro),
                    term_text(t.at("bias_instability"), "bias_instability", gyro),
                    term_text(t.at("random_walk"), "random_walk", gyro)});
  }
  pdf.table({"axis", "white noise N (ARW / VRW)", "bias instability B", "random walk K"}, rows, {60, 170, 150, 120});
  if (n.contains("spec_check") && !n["spec_check"].empty()) {
    pdf.heading("Spec sheet against measured noise (paper Tables 3–4)");
    Rows s;
    for (const auto& c : n["spec_check"]) {
      const std::string axis = c.value("axis", ""), term = c.value("term", "");
      const bool gyro = axis.rfind("gyro", 0) == 0;
      json t = {{"value", num(c, "measured")},
                {"lo", num(c, "measured_lo")},
                {"hi", num(c, "measured_hi")},
                {"identifiable", c.value("identifiable", true)}};
      json lim = {{"value", num(c, "limit")}, {"lo", num(c, "limit")}, {"hi", num(c, "limit")}, {"identifiable", true}};
      std::string limit = term_text(lim, term, gyro);
      limit = limit.substr(0, limit.find(' ')) + limit.substr(limit.rfind(' '));
      s.push_back({axis, term, term_text(t, term, gyro), limit,
                   c.value("verdict", std::string(c.value("pass", false) ? "PASS" : "FAIL"))});
    }
    pdf.table({"axis", "term", "measured [" + level_text(n) + "]", "spec", "verdict"}, s, {55, 85, 190, 100, 70});
    pdf.paragraph(
        "Verdicts at " + level_text(n) +
            " confidence. PASS: even the upper bound is within the limit; FAIL: even the lower bound is beyond it; "
            "MARGINAL: the limit lies within the bounds (or above a term only bounded from above): the data cannot "
            "tell.",
        8.5);
  }
}

void calibration_section(Document& pdf, const json& c, bool gyro) {
  pdf.heading(gyro ? "Calibration: gyroscopes" : "Calibration: accelerometers");
  pdf.paragraph(c.value("model", std::string("")) + ". " +
                c.value("method", std::string(gyro ? "" : "Static poses of unknown orientation: |K(u − b)| = g.")));
  const bool counts = c.value("input_unit", std::string("")) == "counts";
  Rows rows;
  for (int a = 0; a < 3; ++a) {
    const double b = c["bias"][a].get<double>(), sb = c["sigma"]["bias"][a].get<double>();
    const double s = c["scale_factor"][a].get<double>() * 1e6, ss = c["sigma"]["scale_factor"][a].get<double>() * 1e6;
    std::string bias = counts ? f("%.2f ± %.2f counts", b, sb)
                       : gyro ? f("%.3f ± %.3f °/h", b * kRadSToDegH, sb * kRadSToDegH)
                              : f("%.1f ± %.1f µg", b * kMps2ToUg, sb * kMps2ToUg);
    std::vector<std::string> row = {std::string(1, "xyz"[a]), bias, f("%.1f ± %.1f ppm", s, ss)};
    if (gyro && c.contains("scale_factor_nonlinearity_ppm")) {
      const auto& nl = c["scale_factor_nonlinearity_ppm"][a];
      const auto& as = c["scale_factor_asymmetry_ppm"][a];
      row.push_back(nl.is_number() ? f("%.1f ppm", nl.get<double>()) : "n/a");
      row.push_back(as.is_number() ? f("%.1f ppm", as.get<double>()) : "n/a");
    }
    rows.push_back(row);
  }
  if (gyro && c.contains("scale_factor_nonlinearity_ppm"))
    pdf.table({"axis", "bias ± 1σ", "scale factor ± 1σ", "SF nonlinearity", "SF asymmetry"}, rows,
              {40, 140, 120, 100, 100});
  else
    pdf.table({"axis", "bias ± 1σ", "scale factor ± 1σ"}, rows, {40, 170, 150});
  Rows m;
  const json& M = c["misalignment"];
  const json& SM = c["sigma"]["misalignment"];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      if (i == k) continue;
      const double v = M[i][k].get<double>() * kRadToArcsec;
      double s = NAN;
      if (SM.is_array())
        s = SM[i][k].get<double>() * kRadToArcsec;
      else {
        const std::string key = std::string(1, "xyz"[i]) + "xyz"[k];
        if (SM.contains(key)) s = SM[key].get<double>() * kRadToArcsec;
      }
      if (!gyro && k > i) continue;  // the accelerometer triad defines the body frame: M lower triangular
      m.push_back({std::string("M(") + "xyz"[i] + "," + "xyz"[k] + ")",
                   std::isfinite(s) ? f("%.1f ± %.1f ″", v, s) : f("%.1f ″", v)});
    }
  pdf.table({"misalignment", "angle ± 1σ"}, m, {100, 150});
  if (gyro && c.contains("table")) {
    const json& t = c["table"];
    pdf.paragraph(f("Table zero azimuth %.3f ± %.3f°", num(t, "zero_azimuth_deg"), num(t, "zero_azimuth_sigma_deg")) +
                  (t.value("azimuth_estimated", false) ? " (fitted from the Earth rate)." : " (from the plan).") +
                  f(" Window residual rms %.4f °/h calibrated, %.2f °/h with the nominal model.",
                    num(c, "residual_rms_rad_s") * kRadSToDegH, num(c, "residual_rms_before_rad_s") * kRadSToDegH));
  } else if (gyro) {
    pdf.paragraph(f("Gravity direction after each motion: rms %.3f° calibrated, %.3f° with the nominal model.",
                    num(c, "residual_rms_rad") * kRadToDeg, num(c, "residual_rms_before_rad") * kRadToDeg));
  } else {
    pdf.paragraph(f("|f| − g at the poses: rms %.1f µg calibrated, %.1f µg with the nominal model, ",
                    num(c, "residual_rms_mps2") * kMps2ToUg, num(c, "residual_rms_before_mps2") * kMps2ToUg) +
                  std::to_string(c["segments_used"].size()) + " poses.");
  }
}

void alignment_section(Document& pdf, const json& a) {
  pdf.heading("Static initial alignment");
  const json& s = a["sigma_deg"];
  const json& p = a["predicted_sigma_deg"];
  const bool heading = !a.contains("yaw_deg") || a["yaw_deg"].is_number();
  const std::string why = a.value("heading_unobservable_message", std::string("heading NOT observable"));
  pdf.paragraph("Method: " + a.value("method", std::string("")) +
                (a.value("heading_observable", true) ? "."
                 : heading                           ? "; heading NOT observable (forced)."
                                                     : ". Levelled; " + why + "."));
  // Levelled: no heading was determined, so none is printed (alignment.json gives null).
  const auto yaw = [heading](double v) { return heading ? f("%.4f", v) : std::string("not observable"); };
  Rows rows = {{"roll", f("%.4f", num(a, "roll_deg")), f("%.4f", num(s, "roll")), f("%.4f", num(p, "roll")),
                f("%.4f", num(a["coarse"], "roll_deg"))},
               {"pitch", f("%.4f", num(a, "pitch_deg")), f("%.4f", num(s, "pitch")), f("%.4f", num(p, "pitch")),
                f("%.4f", num(a["coarse"], "pitch_deg"))},
               {"yaw (heading)", yaw(num(a, "yaw_deg")), yaw(num(s, "yaw")), f("%.4f", num(p, "yaw")),
                yaw(num(a["coarse"], "yaw_deg"))}};
  pdf.table({"angle [°]", "fine (final)", "1σ (EKF)", "1σ (textbook limit)", "coarse at its stop"}, rows,
            {90, 90, 80, 120, 110});
  const json& c = a["coarse"];
  pdf.paragraph(f("Coarse stage: stop at %.1f s (", num(c, "stop_time_s")) +
                (c.value("stopped_by_rule", false) ? "by the rule" : "the rule did not fire") +
                f("; yaw std over %.0f s below %.2f°). ", num(c, "window_s"), num(c, "threshold_deg")) +
                f("Fine stage: %.1f s. Heading floor of the static base %.3f°.", num(a["fine"], "duration_s"),
                  num(p, "heading_bias_floor")));
  if (!a.contains("errors_vs_reference")) return;
  const json& e = a["errors_vs_reference"];
  pdf.heading("Alignment accuracy against the reference (paper Tables 6–8)");
  for (const char* stage : {"coarse", "fine"}) {
    Rows r;
    for (const char* ang : {"roll", "pitch", "yaw"}) {
      const json& x = e[stage][ang];
      r.push_back({ang, f("%.4f", num(x, "mean")), f("%.4f", num(x, "max")), f("%.4f", num(x, "std")),
                   f("%.4f", num(x, "rmse"))});
    }
    pdf.paragraph(
        std::string(stage) == "coarse" ? "Coarse stage (Table 6), degrees:" : "Fine stage (Table 7), degrees:", 9.5);
    pdf.table({"angle", "mean", "max", "std", "RMSE"}, r, {80, 90, 90, 90, 90});
  }
  const json& fin = e["final"];
  pdf.table(
      {"final error (Table 8) [°]", "roll", "pitch", "yaw"},
      {{"estimate − reference", f("%.4f", num(fin, "roll")), f("%.4f", num(fin, "pitch")), f("%.4f", num(fin, "yaw"))}},
      {150, 90, 90, 90});
  pdf.paragraph(
      "A constant offset between the IMU case and the reference (mounting boresight) shows as the mean with no std; "
      "the std is what the alignment itself scatters.",
      8.5);
}

void history_section(Document& pdf, const json& h) {
  pdf.heading("Unit history: " + h.value("serial", std::string()) + " over " + std::to_string(h.at("sessions").size()) +
              " sessions");
  Rows sessions;
  int i = 0;
  for (const auto& s : h.at("sessions")) {
    std::string stages;
    for (const auto& st : s.at("stages"))
      stages +=
          (stages.empty() ? "" : ", ") + st.value("stage", std::string()) + " " + st.value("verdict", std::string());
    sessions.push_back(
        {std::to_string(++i), s.value("date", std::string()), s.value("operator", std::string()), stages});
  }
  pdf.table({"#", "date", "operator", "stages"}, sessions, {25, 70, 80, 320});
  pdf.paragraph(
      "Repeatability: the scatter of the unit itself between sessions, √(s² − σ̄²) with σ̄ the sessions' own σ, and its "
      "68 % "
      "χ² bounds (docs/sessions.md). Turn-on bias repeatability from the calibrations' biases; scale-factor stability "
      "in ppm.",
      8.5);
  Rows rows;
  const json& p = h.at("parameters");
  const struct {
    const char* prefix;
    const char* unit;
    double k;
  } kShown[] = {{"gyro.bias_", "°/h", kRadSToDegH},
                {"accel.bias_", "µg", kMps2ToUg},
                {"gyro.scale_factor_", "ppm", 1e6},
                {"accel.scale_factor_", "ppm", 1e6}};
  for (const auto& s : kShown)
    for (const char* axis : {"x", "y", "z"}) {
      const std::string key = std::string(s.prefix) + axis;
      if (!p.contains(key)) continue;
      const json& q = p.at(key);
      const std::string rep =
          q.at("repeatability").is_number()
              ? f("%.3g [%.3g, %.3g] ", q.at("repeatability").get<double>() * s.k,
                  q.at("repeatability_lo").get<double>() * s.k, q.at("repeatability_hi").get<double>() * s.k) +
                    s.unit
              : q.value("note", std::string("—"));
      rows.push_back({key, std::to_string(q.value("n", 0)), f("%.4g ", q.value("mean", 0.0) * s.k) + s.unit, rep});
    }
  pdf.table({"figure", "n", "mean", "repeatability [68 %]"}, rows, {130, 30, 110, 225});
}

}  // namespace inswb::report::detail
