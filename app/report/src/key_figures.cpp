// The verdict page's figures: each with its σ or its bounds, in the units labs quote.
#include "key_figures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "text.hpp"

namespace inswb::report::detail {
namespace {

using nlohmann::json;
using Rows = Document::Rows;

const json& options_of(const json& result) {
  static const json kNone = json::object();
  if (!result.contains("provenance") || !result["provenance"].is_object()) return kNone;
  const auto it = result["provenance"].find("options");
  return it != result["provenance"].end() && it->is_object() ? *it : kNone;
}

struct TermUnit {
  double k;
  const char* unit;
};
// noise.json's SI terms in the units of spec sheets (IEEE Std 952 Table B.1 names).
TermUnit unit_of(const std::string& term, bool gyro) {
  if (term == "white") return gyro ? TermUnit{kRadToDeg * 60.0, "°/√h"} : TermUnit{60.0, "(m/s)/√h"};
  if (term == "bias_instability") return gyro ? TermUnit{kRadSToDegH, "°/h"} : TermUnit{kMps2ToUg, "µg"};
  if (term == "random_walk") return gyro ? TermUnit{kRadSToDegH * 60.0, "°/h/√h"} : TermUnit{kMps2ToUg * 60.0, "µg/√h"};
  return {1.0, ""};
}

// "value [lo, hi]", or "< hi" for a term the data only bound from above.
std::string bounded(double value, double lo, double hi, bool identifiable, double k) {
  if (!identifiable) return "< " + f("%.3g", hi * k);
  return f("%.3g [%.3g, %.3g]", value * k, lo * k, hi * k);
}

// The term of one axis: its spec line when the spec sheet has one, else the fit's term.
const json* spec_line(const json& noise, const std::string& axis, const std::string& term) {
  if (!noise.contains("spec_check")) return nullptr;
  for (const auto& c : noise["spec_check"])
    if (str(c, "axis") == axis && str(c, "term") == term) return &c;
  return nullptr;
}

void noise_rows(const json& n, Rows& rows) {
  const struct {
    const char *triad, *term, *label;
  } kShown[] = {{"gyro", "white", "angle random walk"},
                {"gyro", "bias_instability", "gyro bias instability"},
                {"gyro", "random_walk", "rate random walk"},
                {"accel", "white", "velocity random walk"},
                {"accel", "bias_instability", "accel. bias instability"},
                {"accel", "random_walk", "accel. random walk"}};
  for (const auto& s : kShown) {
    const bool gyro = std::string(s.triad) == "gyro";
    const TermUnit u = unit_of(s.term, gyro);
    std::vector<std::string> row = {std::string(s.label) + " [" + u.unit + "]"};
    std::string limit = "—", verdict = "—";
    bool any = false, judged = false;
    int rank = -1;  // the worst verdict over the axes: PASS < MARGINAL < FAIL
    for (const char* a : {"x", "y", "z"}) {
      const std::string axis = std::string(s.triad) + "_" + a;
      if (!n.at("axes").contains(axis)) {
        row.push_back("—");
        continue;
      }
      any = true;
      if (const json* c = spec_line(n, axis, s.term)) {
        judged = true;
        row.push_back(bounded(num(*c, "measured"), num(*c, "measured_lo"), num(*c, "measured_hi"),
                              c->value("identifiable", true), u.k));
        limit = "≤ " + f("%.3g", num(*c, "limit") * u.k);
        const std::string v = spec_verdict(*c);
        rank = std::max(rank, v == "PASS" ? 0 : v == "MARGINAL" ? 1 : 2);
      } else {
        const json& t = n["axes"][axis]["terms"][s.term];
        row.push_back(bounded(num(t, "value"), num(t, "lo"), num(t, "hi"), t.value("identifiable", false), u.k));
      }
    }
    if (!any || (!judged && std::string(s.term) == "random_walk")) continue;  // no spec, and rarely resolved
    if (judged) verdict = rank == 0 ? "PASS" : rank == 1 ? "MARGINAL" : "FAIL";
    row.push_back(limit);
    row.push_back(verdict);
    rows.push_back(row);
  }
}

void calibration_rows(const json& c, bool gyro, Rows& rows) {
  const bool counts = str(c, "input_unit") == "counts";
  std::vector<std::string> bias = {gyro ? (counts ? "gyro bias [counts]" : "gyro bias [°/h]")
                                        : (counts ? "accel. bias [counts]" : "accel. bias [µg]")};
  std::vector<std::string> sf = {gyro ? "gyro scale factor [ppm]" : "accel. scale factor [ppm]"};
  const double k = counts ? 1.0 : gyro ? kRadSToDegH : kMps2ToUg;
  for (int a = 0; a < 3; ++a) {
    bias.push_back(f("%.3g ± %.2g", c["bias"][a].get<double>() * k, c["sigma"]["bias"][a].get<double>() * k));
    sf.push_back(
        f("%.4g ± %.2g", c["scale_factor"][a].get<double>() * 1e6, c["sigma"]["scale_factor"][a].get<double>() * 1e6));
  }
  for (auto* row : {&bias, &sf}) row->insert(row->end(), {"", ""});
  rows.push_back(bias);
  rows.push_back(sf);
}

void alignment_rows(const json& a, Rows& rows) {
  const bool heading = !(a.contains("yaw_deg") && a["yaw_deg"].is_null());
  const json* ref = a.contains("errors_vs_reference") ? &a["errors_vs_reference"]["final"] : nullptr;
  for (const char* ang : {"roll", "pitch", "yaw"}) {
    const bool yaw = std::string(ang) == "yaw";
    const std::string est =
        yaw && !heading ? "not observable"
                        : f("%.4f ± %.4f", num(a, (std::string(ang) + "_deg").c_str()), num(a["sigma_deg"], ang));
    const std::string err = ref && (!yaw || heading) ? f("%+.4f", num(*ref, ang)) : "no reference";
    // A levelled result has no heading: its textbook σ (hundreds of degrees) says only that.
    const std::string limit = yaw && !heading ? "—" : f("%.4f", num(a["predicted_sigma_deg"], ang));
    rows.push_back({yaw ? "heading" : ang, est, err, limit});
  }
}

void repeatability_rows(const json& h, Rows& rows) {
  const json& p = h.at("parameters");
  const struct {
    const char *key, *label;
    double k;
  } kShown[] = {{"accel.bias_", "accel. bias [µg]", kMps2ToUg}, {"gyro.bias_", "gyro bias [°/h]", kRadSToDegH}};
  for (const auto& s : kShown) {
    std::vector<std::string> row = {s.label};
    bool any = false;
    for (const char* a : {"x", "y", "z"}) {
      const std::string key = std::string(s.key) + a;
      if (!p.contains(key) || !p[key]["repeatability"].is_number()) {
        row.push_back(p.contains(key) ? str(p[key], "note", "—") : "—");
        continue;
      }
      any = true;
      // A zero scatter is below what the sessions' own σ resolve, not a perfect unit: its note says so.
      if (!(p[key]["repeatability_hi"].get<double>() > 0.0)) {
        row.push_back(str(p[key], "note", "below the sessions' own σ"));
        continue;
      }
      row.push_back(bounded(p[key]["repeatability"].get<double>(), p[key]["repeatability_lo"].get<double>(),
                            p[key]["repeatability_hi"].get<double>(), true, s.k));
    }
    if (any) rows.push_back(row);
  }
}

}  // namespace

std::string site_of(const Results& r) {
  for (const auto* j : {&r.alignment, &r.inspect, &r.accel, &r.gyro, &r.noise}) {
    if (!*j) continue;
    const json& o = options_of(**j);
    if (!o.contains("lat_deg") || !o["lat_deg"].is_number()) continue;
    return f("latitude %.4f°", o["lat_deg"].get<double>()) +
           (o.contains("lon_deg") && o["lon_deg"].is_number() ? f(", longitude %.4f°", o["lon_deg"].get<double>())
                                                              : "") +
           (o.contains("height_m") && o["height_m"].is_number() ? f(", height %.1f m", o["height_m"].get<double>())
                                                                : "");
  }
  return "not recorded";
}

std::string profile_of(const Results& r) {
  for (const auto* j : {&r.noise, &r.alignment, &r.inspect, &r.gyro, &r.accel}) {
    if (!*j) continue;
    const json& o = options_of(**j);
    if (o.contains("profile") && o["profile"].is_string() && !o["profile"].get<std::string>().empty())
      return std::filesystem::path(o["profile"].get<std::string>()).stem().string();
  }
  return "not recorded";
}

std::string spec_verdict(const json& c) {
  const bool pass = c.contains("pass") && c["pass"].is_boolean() && c["pass"].get<bool>();
  return str(c, "verdict", pass ? "PASS" : "FAIL");
}

std::string spec_line_text(const json& c) {
  const std::string axis = str(c, "axis"), term = str(c, "term");
  const TermUnit u = unit_of(term, axis.rfind("gyro", 0) == 0);
  return bounded(num(c, "measured"), num(c, "measured_lo"), num(c, "measured_hi"), c.value("identifiable", true), u.k) +
         " against ≤ " + f("%.3g ", num(c, "limit") * u.k) + u.unit;
}

StageVerdict thermal_verdict(const Results& r) {
  if (!r.thermal) return {"thermal calibration", "not run", "no thermal_calibration.json in the folder"};
  const json& held = arr(*r.thermal, "held_out");
  double worst = -1.0;
  std::string where;
  for (const auto& h : held)
    for (const auto& p : arr(h, "parameters")) {
      const double z = std::abs(num(p, "normalized_residual"));
      if (std::isfinite(z) && z > worst) worst = z, where = str(p, "name");
    }
  if (held.empty()) return {"thermal calibration", "not judged", "no held-out plateau to check the model with"};
  if (worst < 0.0)
    return {"thermal calibration", "not judged", "the held-out plateaus have no residual against the model"};
  if (worst > 3.0)
    return {"thermal calibration", "FAIL", where + f(" of a held-out plateau is %.1fσ from the model", worst)};
  return {"thermal calibration", "PASS",
          f("every held-out parameter within %.1fσ of the model (worst: ", worst) + where + ")"};
}

void key_figures(Document& doc, const Results& r) {
  if (r.accel || r.gyro) {
    doc.subheading("Calibration (± 1σ)");
    Rows rows;
    if (r.accel) calibration_rows(*r.accel, false, rows);
    if (r.gyro) calibration_rows(*r.gyro, true, rows);
    for (auto& row : rows) row.resize(4);
    doc.table({"figure", "x", "y", "z"}, rows, {140, 121, 121, 121});
  }
  if (r.noise) {
    doc.subheading("Noise against the spec sheet (value [" + level_text(*r.noise) + " bounds])");
    Rows rows;
    noise_rows(*r.noise, rows);
    doc.table({"figure", "x", "y", "z", "spec", "verdict"}, rows, {110, 95, 95, 95, 50, 58});
  }
  if (r.alignment) {
    doc.subheading("Static alignment [°]");
    Rows rows;
    alignment_rows(*r.alignment, rows);
    doc.table({"angle", "estimate ± 1σ (EKF)", "estimate − reference", "1σ textbook limit"}, rows, {80, 150, 140, 133});
  }
  if (r.history && r.history->at("sessions").size() >= 2) {
    doc.subheading("Repeatability over " + std::to_string(r.history->at("sessions").size()) +
                   " sessions (turn-on to turn-on, 68 % bounds)");
    Rows rows;
    repeatability_rows(*r.history, rows);
    if (rows.empty()) doc.paragraph("Not yet: the history's sessions do not resolve it.", 8.5);
    if (!rows.empty()) doc.table({"figure", "x", "y", "z"}, rows, {140, 121, 121, 121});
  }
}

}  // namespace inswb::report::detail
