#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>
#include <inswb/report/report.hpp>

#include "chart.hpp"
#include "figures.hpp"
#include "pdf.hpp"
#include "results.hpp"
#include "thermal_pages.hpp"

namespace inswb::report {
namespace {

using detail::Document;
using detail::PdfDocument;
using detail::Results;
using nlohmann::json;
using Rows = std::vector<std::vector<std::string>>;

constexpr double kRadToDeg = units::kRadToDeg, kRadSToDegH = units::rad_s_to_deg_h(1.0),
                 kMps2ToUg = units::mps2_to_ug(1.0);
constexpr double kRadToArcsec = units::rad_to_arcsec(1.0);

std::string f(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

double num(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

// A noise term in the units labs quote, with its 68 % bounds.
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
                n.value("statistic", std::string("oadev")) +
                " with χ² 68.3 % bounds (Greenhall–Riley EDF). Values [68 % bounds]; '<' marks a term the data cannot "
                "resolve (an upper bound).");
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
    pdf.table({"axis", "term", "measured [68 %]", "spec", "verdict"}, s, {55, 85, 190, 100, 70});
    pdf.paragraph(
        "PASS: even the upper 68 % bound is within the limit; FAIL: even the lower bound is beyond it; MARGINAL: the "
        "limit lies within the bounds (or above a term only bounded from above): the data cannot tell.",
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

std::string site_of(const Results& r) {
  for (const auto* j : {&r.alignment, &r.inspect, &r.accel, &r.gyro}) {
    if (!*j || !(**j).contains("provenance")) continue;
    const json& o = (**j)["provenance"].value("options", json::object());
    if (o.contains("lat_deg"))
      return f("latitude %.4f°", o["lat_deg"].get<double>()) +
             (o.contains("lon_deg") ? f(", longitude %.4f°", o["lon_deg"].get<double>()) : "") +
             (o.contains("height_m") ? f(", height %.1f m", o["height_m"].get<double>()) : "");
  }
  return "not recorded";
}

std::string device_of(const Results& r) {
  for (const auto* j : {&r.noise, &r.alignment, &r.inspect, &r.gyro, &r.accel}) {
    if (!*j || !(**j).contains("provenance")) continue;
    const json& o = (**j)["provenance"].value("options", json::object());
    if (o.contains("profile") && o["profile"].is_string() && !o["profile"].get<std::string>().empty())
      return std::filesystem::path(o["profile"].get<std::string>()).stem().string() + " (profile)";
  }
  return "not recorded";
}

void title_page(Document& pdf, const Results& r, const ReportOptions& o, const std::vector<std::string>& present,
                const std::vector<std::string>& missing) {
  pdf.title("INS characterization report");
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  pdf.table({"", ""},
            {{"device", o.device.empty() ? device_of(r) : o.device},
             {"serial", o.serial.empty() ? "not given (--serial)" : o.serial},
             {"site", site_of(r)},
             {"date", date},
             {"inswb", o.version},
             {"results", r.dir.string()}},
            {90, 425});
  std::string p, m;
  for (const auto& s : present) p += (p.empty() ? "" : "; ") + s;
  for (const auto& s : missing) m += (m.empty() ? "" : "; ") + s;
  pdf.paragraph("Sections: " + p + ".");
  if (!m.empty()) pdf.paragraph("Left out (their result files are absent): " + m + ".");
  pdf.heading("Provenance");
  pdf.paragraph("SHA-256 of every result file and of every input its provenance lists:", 9);
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& file : r.files) files.push_back({file.filename().string(), o.sha256 ? o.sha256(file) : ""});
  for (const auto* j : {&r.accel, &r.gyro, &r.noise, &r.inspect, &r.alignment, &r.thermal}) {
    if (!*j || !(**j).contains("provenance")) continue;
    for (const auto& in : (**j)["provenance"].value("inputs", json::array())) {
      const std::string path = in.value("path", "");
      const std::string sha = in.contains("sha256") && in["sha256"].is_string() ? in["sha256"].get<std::string>()
                                                                                : "(a stream, read once: not hashed)";
      if (std::none_of(files.begin(), files.end(), [&](const auto& x) { return x.second == sha; }))
        files.push_back({path, sha});
    }
  }
  for (const auto& [path, sha] : files) {
    std::string shown = path.size() > 70 ? "…" + path.substr(path.size() - 69) : path;
    pdf.paragraph(shown, 7.5, true);
    pdf.paragraph("    " + sha, 7.5, true);
  }
  pdf.heading("Resolved options");
  pdf.paragraph("report: backend " + o.backend + ", " + std::to_string(o.dpi) + " dpi", 8, true);
  for (const auto* j : {&r.accel, &r.gyro, &r.noise, &r.inspect, &r.alignment, &r.thermal}) {
    if (!*j || !(**j).contains("provenance")) continue;
    const json& pv = (**j)["provenance"];
    pdf.paragraph(pv.value("command", std::string("?")) + ": " + pv.value("options", json::object()).dump(), 7.5, true);
  }
}

}  // namespace

namespace {

// A folder removed on destruction unless released: the figures are staged beside their final
// place and appear only with a finished PDF.
struct StagedFolder {
  std::filesystem::path path;
  bool keep = false;
  ~StagedFolder() {
    std::error_code ec;
    if (!keep) std::filesystem::remove_all(path, ec);
  }
};

// Moves the figures this report made into `final_dir`, each renamed over its older self: the
// folder may hold the user's own files (`-o OTHER/x.pdf` puts the figures in OTHER/figures), and
// they stay.
void install_figures(const std::vector<detail::Figure>& figs, const std::filesystem::path& final_dir) {
  std::error_code ec;
  std::filesystem::create_directories(final_dir, ec);
  if (!std::filesystem::is_directory(final_dir))
    throw InputError(final_dir.string(), 0, 0,
                     "cannot hold the report's figures (" + (ec ? ec.message() : std::string("not a folder")) + ")");
  for (const auto& fig : figs) std::filesystem::rename(fig.png, final_dir / fig.png.filename());
}

}  // namespace

bool has_history(const Results& r) {
  return r.history && r.history->contains("sessions") && r.history->at("sessions").size() >= 2;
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

ReportSummary build_report(const ReportOptions& o) {
  if (o.backend != "auto" && o.backend != "egl" && o.backend != "x")
    throw InputError("--backend '" + o.backend + "' is not one of: auto, egl, x");
  const Results r = detail::load_results(o.dir);
  ReportSummary out;
  out.pdf = o.pdf.empty() ? o.dir / "report.pdf" : o.pdf;
  // Everything the report writes lands beside the PDF: the results folder may be read-only.
  const std::filesystem::path out_dir = out.pdf.has_parent_path() ? out.pdf.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(out_dir, ec))
    throw InputError(out.pdf.string(), 0, 0, "the folder of the report does not exist");
  if (std::filesystem::is_directory(out.pdf, ec))
    throw InputError(out.pdf.string(), 0, 0, "is a folder: give the PDF's file name");
  out.figures_dir = out_dir / "figures";
  if (std::filesystem::exists(out.figures_dir, ec) && !std::filesystem::is_directory(out.figures_dir, ec))
    throw InputError(out.figures_dir.string(), 0, 0, "is a file: the report's figures go into a folder of that name");
  StagedFolder staged{out_dir / (".figures.inswb-tmp-" + std::to_string(::getpid()))};
  std::filesystem::remove_all(staged.path, ec);
  if (!std::filesystem::create_directory(staged.path, ec))
    throw InputError(out_dir.string(), 0, 0,
                     "cannot write the report here (" + ec.message() + "): give -o in a writable folder");
  const auto section = [&](bool have, const char* name, const char* needs) {
    (have ? out.sections : out.missing).push_back(have ? std::string(name) : std::string(name) + " (" + needs + ")");
  };
  section(r.accel.has_value(), "accelerometer calibration", "accel_calibration.json");
  section(r.gyro.has_value(), "gyro calibration", "gyro_calibration.json");
  section(r.noise.has_value(), "Allan characterization", "noise.json");
  section(r.alignment.has_value() && r.alignment_csv.has_value(), "alignment", "alignment.json and alignment.csv");
  section(r.preprocessing.has_value(), "preprocessing", "preprocessing.csv");
  section(r.inspect.has_value(), "log inspection", "inspect.json");
  if (has_history(r)) out.sections.push_back("unit history");    // optional: a folder without a history lacks nothing
  if (r.thermal) out.sections.push_back("thermal calibration");  // optional too: a lab procedure of its own

  const int width = static_cast<int>(std::lround(7.2 * o.dpi)), height = static_cast<int>(std::lround(4.3 * o.dpi));
  detail::ChartRenderer renderer(width, height, o.dpi, o.backend);
  const std::vector<detail::Figure> figs = detail::render_figures(r, renderer, staged.path);

  const std::filesystem::path tmp = out.pdf.string() + ".inswb-tmp";
  // A failed composition leaves no half-written PDF behind.
  struct RemoveUnlessRenamed {
    const std::filesystem::path& path;
    bool keep = false;
    ~RemoveUnlessRenamed() {
      std::error_code ec;
      if (!keep) std::filesystem::remove(path, ec);
    }
  } guard{tmp};
  {
    PdfDocument pdf(tmp);
    title_page(pdf, r, o, out.sections, out.missing);
    const auto figures_of = [&](const char* sec) {
      for (const auto& fig : figs)
        if (fig.section == sec) pdf.figure(fig);
    };
    if (r.accel || r.gyro) {
      pdf.new_page();
      if (r.accel) calibration_section(pdf, *r.accel, false);
      if (r.gyro) calibration_section(pdf, *r.gyro, true);
      figures_of("calibration");
    }
    if (r.noise) {
      pdf.new_page();
      noise_section(pdf, *r.noise);
      figures_of("characterization");
    }
    if (r.alignment) {
      pdf.new_page();
      alignment_section(pdf, *r.alignment);
      figures_of("alignment");
    } else if (r.preprocessing) {
      pdf.new_page();
      figures_of("alignment");
    }
    if (r.inspect) {
      pdf.heading("The log");
      figures_of("log");
    }
    if (has_history(r)) {
      pdf.new_page();
      history_section(pdf, *r.history);
      figures_of("history");
    }
    if (r.thermal) detail::thermal_section(pdf, *r.thermal, figs);
    out.pages = pdf.finish();
  }
  throw_if_cancelled();
  install_figures(figs, out.figures_dir);
  std::filesystem::rename(tmp, out.pdf);
  guard.keep = true;
  for (const auto& fig : figs) out.figures.push_back(out.figures_dir / fig.png.filename());
  return out;
}

}  // namespace inswb::report
