// Page 1: what a lab's customer reads first (docs/report.md "The verdict page").
#include "verdict_page.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "key_figures.hpp"
#include "text.hpp"

namespace inswb::report::detail {
namespace {

using nlohmann::json;

// The manifest's record of a session stage ("accel", "gyro", "allan", "align", "thermal").
const json* manifest_stage(const Results& r, const char* key) {
  if (!r.manifest) return nullptr;
  const auto it = r.manifest->find("stages");
  if (it == r.manifest->end() || !it->is_object() || !it->contains(key)) return nullptr;
  const json& s = (*it)[key];
  return s.is_object() ? &s : nullptr;
}

StageVerdict absent(const Results& r, const char* stage, const char* key, const char* file) {
  if (const json* m = manifest_stage(r, key)) {
    const double code = num(*m, "exit_code");
    if (std::isfinite(code) && code != 0)
      return {stage, "FAIL", f("the session's stage exited with code %.0f and wrote no ", code) + file};
  }
  return {stage, "not run", std::string("no ") + file + " in the folder"};
}

// Calibrations have no limit in a spec sheet: the verdict is the fit's own health.
StageVerdict calibration_verdict(const json& c, const char* stage) {
  const std::string checks = c.contains("input_checks") ? c["input_checks"].value("status", std::string()) : "";
  const std::string solver = c.value("solver", std::string());
  const double chi2 = num(c, "reduced_chi2");
  if (checks == "failed") return {stage, "FAIL", "the input checks failed (forced past them)"};
  if (solver.find("Termination:") != std::string::npos && solver.find("Termination: CONVERGENCE") == std::string::npos)
    return {stage, "FAIL", "the solver did not converge: " + solver.substr(solver.find("Termination:"))};
  // σ is already scaled by max(1, χ²/ν) (docs/calibration.md): scatter beyond the white noise (bias
  // instability between windows) widens it; only residuals ten times the noise say the model misses an error.
  if (std::isfinite(chi2) && chi2 > kCalibrationChi2Limit)
    return {stage, "MARGINAL",
            f("the residuals are √(χ²/ν) = %.1f times what the noise explains: the model misses an error",
              std::sqrt(chi2))};
  if (checks != "passed" && !checks.empty()) return {stage, "MARGINAL", "the input checks warned (" + checks + ")"};
  if (std::isfinite(chi2) && chi2 > 1.0)
    return {
        stage, "PASS",
        f("converged; the residuals scatter %.1f times the white noise (bias instability between ", std::sqrt(chi2)) +
            (std::string(stage).rfind("gyro", 0) == 0 ? "windows" : "poses") + "), every σ widened by as much"};
  return {stage, "PASS",
          std::isfinite(chi2) ? f("converged; residuals within the noise (χ²/ν = %.2f)", chi2) : "converged"};
}

StageVerdict noise_verdict(const json& n) {
  const std::string level = level_text(n);
  const json checks = n.value("spec_check", json::array());
  if (checks.empty()) return {"Allan characterization", "not judged", "no spec sheet to compare with (--profile)"};
  int fails = 0, marginal = 0;
  for (const auto& c : checks) {
    const std::string v = c.value("verdict", std::string(c.value("pass", false) ? "PASS" : "FAIL"));
    fails += v == "FAIL";
    marginal += v == "MARGINAL";
  }
  const std::string counts = std::to_string(checks.size()) + " spec lines at " + level + " confidence";
  if (fails) return {"Allan characterization", "FAIL", std::to_string(fails) + " of " + counts + " beyond the limit"};
  if (marginal)
    return {"Allan characterization", "MARGINAL",
            std::to_string(marginal) + " of " + counts + " undecided by the data"};
  return {"Allan characterization", "PASS", "all " + counts + " within the spec sheet"};
}

StageVerdict alignment_verdict(const json& a) {
  const std::string status = a.value("status", std::string("ok"));
  if (status != "ok") return {"static alignment", "FAIL", "status " + status};
  const bool heading = a.value("heading_observable", true) && !(a.contains("yaw_deg") && a["yaw_deg"].is_null());
  if (a.contains("errors_vs_reference")) {
    const json& e = a["errors_vs_reference"]["final"];
    const json& s = a["sigma_deg"];
    for (const char* ang : {"roll", "pitch", "yaw"}) {
      const double err = num(e, ang), sig = num(s, ang);
      // The filter's own 3σ: a reference beyond it means the σ is not to be trusted (or the mount is off).
      if (std::isfinite(err) && std::isfinite(sig) && std::abs(err) > 3.0 * sig)
        return {"static alignment", "FAIL",
                std::string(ang) + f(" is %.4f° from the reference, beyond 3σ (σ = %.4f°)", err, sig)};
    }
  }
  if (!heading) return {"static alignment", "MARGINAL", "levelled only: the heading is not observable here"};
  return {"static alignment", "PASS",
          a.contains("errors_vs_reference") ? "roll, pitch and heading within 3σ of the reference"
                                            : "consistent filter (no reference to compare with)"};
}

StageVerdict inspect_verdict(const json& i) {
  int fails = 0, warns = 0;
  for (const auto& x : i.value("findings", json::array())) {
    fails += x.value("verdict", std::string()) == "FAIL";
    warns += x.value("verdict", std::string()) == "WARN";
  }
  if (fails) return {"log inspection", "FAIL", std::to_string(fails) + " failed check(s)"};
  if (warns) return {"log inspection", "MARGINAL", std::to_string(warns) + " warning(s)"};
  return {"log inspection", "PASS", "time, gaps, units, saturation and motion checks passed"};
}

std::string first_date(const Results& r) {
  std::string latest;
  if (r.manifest && r.manifest->contains("stages") && (*r.manifest)["stages"].is_object())
    for (const auto& [k, s] : (*r.manifest)["stages"].items())
      if (s.is_object() && s.contains("finished") && s["finished"].is_string())
        latest = std::max(latest, s["finished"].get<std::string>());
  if (!latest.empty()) return latest.substr(0, 10) + " " + latest.substr(11, 5) + " UTC (the session's last stage)";
  if (r.history && !r.history->at("sessions").empty())
    return r.history->at("sessions").back().value("date", std::string()) + " (the unit's history)";
  return "not recorded (no manifest.json: run through inswb run)";
}

}  // namespace

UnitInfo unit_info(const Results& r, const std::string& serial, const std::string& device) {
  UnitInfo u;
  u.serial = serial;
  if (u.serial.empty() && r.manifest) u.serial = r.manifest->value("serial", std::string());
  if (u.serial.empty() && r.history) u.serial = r.history->value("serial", std::string());
  if (u.serial.empty()) u.serial = "not given (--serial)";
  u.name = device;
  if (u.name.empty() && r.history) u.name = r.history->value("name", std::string());
  u.profile = profile_of(r);
  if (u.name.empty()) u.name = u.profile;
  u.site = site_of(r);
  u.date = first_date(r);
  return u;
}

std::vector<StageVerdict> stage_verdicts(const Results& r) {
  std::vector<StageVerdict> out;
  out.push_back(r.accel ? calibration_verdict(*r.accel, "accelerometer calibration")
                        : absent(r, "accelerometer calibration", "accel", "accel_calibration.json"));
  out.push_back(r.gyro ? calibration_verdict(*r.gyro, "gyro calibration")
                       : absent(r, "gyro calibration", "gyro", "gyro_calibration.json"));
  if (r.thermal || manifest_stage(r, "thermal")) out.push_back(thermal_verdict(r));
  out.push_back(r.noise ? noise_verdict(*r.noise) : absent(r, "Allan characterization", "allan", "noise.json"));
  if (r.inspect) out.push_back(inspect_verdict(*r.inspect));
  out.push_back(r.alignment ? alignment_verdict(*r.alignment)
                            : absent(r, "static alignment", "align", "alignment.json"));
  return out;
}

std::vector<std::string> attention(const Results& r, const std::vector<std::string>& missing) {
  std::vector<std::string> fails, others;
  for (const StageVerdict& s : stage_verdicts(r))
    if (s.verdict == "FAIL" || s.verdict == "MARGINAL")
      (s.verdict == "FAIL" ? fails : others).push_back(s.stage + ": " + s.verdict + ", " + s.why + ".");
  if (r.noise)
    for (const auto& c : r.noise->value("spec_check", json::array())) {
      const std::string v = c.value("verdict", std::string());
      if (v == "FAIL" || v == "MARGINAL")
        (v == "FAIL" ? fails : others)
            .push_back(c.value("axis", std::string()) + " " + c.value("term", std::string()) + ": " + v + " at " +
                       level_text(*r.noise) + " (" + spec_line_text(c) + ").");
    }
  if (r.inspect)
    for (const auto& x : r.inspect->value("findings", json::array()))
      if (x.value("verdict", std::string()) == "WARN")
        others.push_back("log: " + x.value("check", std::string()) + ": " + x.value("message", std::string()) + ".");
  for (const auto& m : missing) others.push_back("left out: " + m + ".");
  fails.insert(fails.end(), others.begin(), others.end());
  return fails;
}

void verdict_page(Document& doc, const Results& r, const UnitInfo& u, const std::vector<std::string>& missing) {
  doc.title("INS characterization report");
  doc.table({"unit", ""},
            {{"serial", u.serial}, {"name", u.name}, {"profile", u.profile}, {"site", u.site}, {"date", u.date}},
            {80, 423});
  doc.subheading("Verdict per stage");
  Document::Rows rows;
  for (const StageVerdict& s : stage_verdicts(r)) rows.push_back({s.stage, s.verdict, s.why});
  doc.table({"stage", "verdict", "what decided it"}, rows, {130, 60, 313});
  key_figures(doc, r);
  doc.subheading("Needs attention");
  const std::vector<std::string> items = attention(r, missing);
  if (items.empty()) doc.paragraph("Nothing: every stage passed and no check warned.");
  for (const auto& s : items) doc.paragraph("• " + s, 8.5);
  doc.paragraph(
      "The files, their SHA-256 and the options each stage ran with are in the appendix at the end; the sections "
      "after this page give every figure in full.",
      8);
}

}  // namespace inswb::report::detail
