// Page 1: what a lab's customer reads first (docs/report.md "The verdict page").
#include "verdict_page.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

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

// The manifest's exit code of the stage's last run; 0 when it has none.
int last_exit(const Results& r, const char* key) {
  const json* m = manifest_stage(r, key);
  const double code = m ? num(*m, "exit_code") : NAN;
  return std::isfinite(code) ? static_cast<int>(code) : 0;
}

constexpr int kSpecFailedExit = 4;  // app/exit_codes.hpp: the results are written, a spec line failed

StageVerdict absent(const Results& r, const char* stage, const char* key, const char* file) {
  if (const int code = last_exit(r, key); code != 0)
    return {stage, "FAIL", "the session's stage exited with code " + std::to_string(code) + " and wrote no " + file};
  return {stage, "not run", std::string("no ") + file + " in the folder"};
}

bool have_file(const Results& r, const std::string& key) {
  if (key == "accel") return r.accel.has_value();
  if (key == "gyro") return r.gyro.has_value();
  if (key == "thermal") return r.thermal.has_value();
  if (key == "allan") return r.noise.has_value();
  if (key == "align") return r.alignment.has_value();
  return false;
}

// A stage whose last run failed keeps its previous results (the session restores them): the file
// on the page is not this run's, so the stage fails whatever the file says.
std::optional<StageVerdict> failed_run(const Results& r, const char* stage, const char* key, const char* file) {
  const json* rec = manifest_stage(r, key);
  if (rec && !str(*rec, "blocked_by").empty())
    return StageVerdict{stage, "FAIL",
                        "not run in the session's latest run (its " + str(*rec, "blocked_by") + " stage failed)" +
                            (have_file(r, key) ? "; the " + std::string(file) + " shown is from an earlier run" : "")};
  const int code = last_exit(r, key);
  if (code == 0 || code == kSpecFailedExit) return std::nullopt;
  // No fingerprint: the session did not run the stage (an upstream stage or an input failed).
  const json* m = manifest_stage(r, key);
  const bool ran = m && !str(*m, "fingerprint").empty();
  std::string why = ran ? "the session's last run of the stage exited with code " + std::to_string(code)
                        : "the session's last run could not run the stage (an upstream stage or an input failed)";
  if (have_file(r, key)) why += "; the " + std::string(file) + " shown is from an earlier run";
  return StageVerdict{stage, "FAIL", why};
}

// The first finding of `verdict` in a result's input checks, for the page.
std::string finding(const json& c, const char* verdict) {
  if (!c.contains("input_checks") || !c["input_checks"].is_object()) return "";
  for (const auto& x : arr(c["input_checks"], "findings"))
    if (str(x, "verdict") == verdict) return str(x, "check") + ": " + str(x, "message");
  return "";
}

// Calibrations have no limit in a spec sheet: the verdict is the fit's own health.
StageVerdict calibration_verdict(const json& c, const char* stage) {
  const std::string checks = c.contains("input_checks") ? str(c["input_checks"], "status") : "";
  const std::string solver = str(c, "solver");
  const double chi2 = num(c, "reduced_chi2");
  // input_options.cpp writes "passed", or "overridden" when --force ran past a failed check.
  if (checks == "overridden" || checks == "failed")
    return {stage, "FAIL", "forced past a failed input check (" + finding(c, "FAIL") + ")"};
  if (solver.find("Termination:") != std::string::npos && solver.find("Termination: CONVERGENCE") == std::string::npos)
    return {stage, "FAIL", "the solver did not converge: " + solver.substr(solver.find("Termination:"))};
  // σ is already scaled by max(1, χ²/ν) (docs/calibration.md): scatter beyond the white noise (bias
  // instability between windows) widens it; only residuals ten times the noise say the model misses an error.
  if (std::isfinite(chi2) && chi2 > kCalibrationChi2Limit)
    return {stage, "MARGINAL",
            f("the residuals are √(χ²/ν) = %.1f times what the noise explains: the model misses an error",
              std::sqrt(chi2))};
  if (const std::string w = finding(c, "WARN"); !w.empty())
    return {stage, "MARGINAL", "an input check warned (" + w + ")"};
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
  const json& checks = arr(n, "spec_check");
  if (checks.empty()) return {"Allan characterization", "not judged", "no spec sheet to compare with (--profile)"};
  int fails = 0, marginal = 0;
  for (const auto& c : checks) {
    const std::string v = spec_verdict(c);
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
  const std::string status = str(a, "status", "ok");
  // align_output.cpp writes "ok", or "levelled" when the heading was not observable.
  if (status != "ok" && status != "levelled") return {"static alignment", "FAIL", "status " + status};
  const bool heading =
      status == "ok" && a.value("heading_observable", true) && !(a.contains("yaw_deg") && a["yaw_deg"].is_null());
  std::string compared;
  if (a.contains("errors_vs_reference")) {
    const json& e = a["errors_vs_reference"]["final"];
    const json& s = a["sigma_deg"];
    for (const char* ang : {"roll", "pitch", "yaw"}) {
      const double err = num(e, ang), sig = num(s, ang);
      if (std::isfinite(err) && std::isfinite(sig))
        compared += (compared.empty() ? "" : ", ") + std::string(std::string(ang) == "yaw" ? "heading" : ang);
      // The filter's own 3σ: a reference beyond it means the σ is not to be trusted (or the mount is off).
      if (std::isfinite(err) && std::isfinite(sig) && std::abs(err) > 3.0 * sig)
        return {"static alignment", "FAIL",
                std::string(ang) + f(" is %.4f° from the reference, beyond 3σ (σ = %.4f°)", err, sig)};
    }
  }
  if (!heading) return {"static alignment", "MARGINAL", "levelled only: the heading is not observable here"};
  // Consistency, not accuracy: the σ themselves are on the page (a heading σ of 2° passes 6°).
  return {"static alignment", "PASS",
          !compared.empty() ? "the reference's " + compared + " within 3σ of the filter's own σ"
                            : "consistent filter (no reference to compare with)"};
}

StageVerdict inspect_verdict(const json& i) {
  int fails = 0, warns = 0;
  for (const auto& x : arr(i, "findings")) {
    fails += str(x, "verdict") == "FAIL";
    warns += str(x, "verdict") == "WARN";
  }
  if (fails) return {"log inspection", "FAIL", std::to_string(fails) + " failed check(s)"};
  if (warns) return {"log inspection", "MARGINAL", std::to_string(warns) + " warning(s)"};
  return {"log inspection", "PASS", "time, gaps, units, saturation and motion checks passed"};
}

// The date of the tests: the session file's (in the manifest, or history.json's latest), else when
// its stages ran.
std::string first_date(const Results& r) {
  if (r.manifest && !str(*r.manifest, "date").empty()) return str(*r.manifest, "date") + " (the session's date)";
  if (r.history && !r.history->at("sessions").empty())
    return str(r.history->at("sessions").back(), "date") + " (the session's date)";
  std::string latest;
  if (r.manifest && r.manifest->contains("stages") && (*r.manifest)["stages"].is_object())
    for (const auto& [k, s] : (*r.manifest)["stages"].items())
      if (k != "report" && s.is_object() && s.contains("finished") && s["finished"].is_string())
        latest = std::max(latest, s["finished"].get<std::string>());
  if (!latest.empty()) return latest.substr(0, 10) + " " + latest.substr(11, 5) + " UTC (processed)";
  return "not recorded (no manifest.json: run through inswb run)";
}

}  // namespace

UnitInfo unit_info(const Results& r, const std::string& serial, const std::string& device) {
  UnitInfo u;
  u.serial = serial;
  if (u.serial.empty() && r.manifest) u.serial = str(*r.manifest, "serial");
  if (u.serial.empty() && r.history) u.serial = str(*r.history, "serial");
  if (u.serial.empty()) u.serial = "not given (--serial)";
  u.name = device;
  if (u.name.empty() && r.history) u.name = str(*r.history, "name");
  u.profile = profile_of(r);
  if (u.name.empty()) u.name = u.profile;
  u.site = site_of(r);
  u.date = first_date(r);
  return u;
}

std::vector<StageVerdict> stage_verdicts(const Results& r) {
  const auto one = [&r](bool have, const char* stage, const char* key, const char* file, auto judge) {
    if (auto failed = failed_run(r, stage, key, file)) return *failed;
    return have ? judge() : absent(r, stage, key, file);
  };
  std::vector<StageVerdict> out;
  out.push_back(one(r.accel.has_value(), "accelerometer calibration", "accel", "accel_calibration.json",
                    [&] { return calibration_verdict(*r.accel, "accelerometer calibration"); }));
  out.push_back(one(r.gyro.has_value(), "gyro calibration", "gyro", "gyro_calibration.json",
                    [&] { return calibration_verdict(*r.gyro, "gyro calibration"); }));
  if (r.thermal || manifest_stage(r, "thermal"))
    out.push_back(one(r.thermal.has_value(), "thermal calibration", "thermal", "thermal_calibration.json",
                      [&] { return thermal_verdict(r); }));
  out.push_back(one(r.noise.has_value(), "Allan characterization", "allan", "noise.json",
                    [&] { return noise_verdict(*r.noise); }));
  if (r.inspect) out.push_back(inspect_verdict(*r.inspect));
  out.push_back(one(r.alignment.has_value(), "static alignment", "align", "alignment.json",
                    [&] { return alignment_verdict(*r.alignment); }));
  return out;
}

std::vector<std::string> attention(const Results& r, const std::vector<std::string>& missing) {
  std::vector<std::string> fails, others, notes;  // notes last: a PASS that is worth a look
  for (const StageVerdict& s : stage_verdicts(r))
    if (s.verdict == "FAIL" || s.verdict == "MARGINAL")
      (s.verdict == "FAIL" ? fails : others).push_back(s.stage + ": " + s.verdict + ", " + s.why + ".");
  if (r.noise)
    for (const auto& c : arr(*r.noise, "spec_check")) {
      const std::string v = spec_verdict(c);
      if (v == "FAIL" || v == "MARGINAL")
        (v == "FAIL" ? fails : others)
            .push_back(str(c, "axis") + " " + str(c, "term") + ": " + v + " at " + level_text(*r.noise) + " (" +
                       spec_line_text(c) + ").");
    }
  if (r.inspect)
    for (const auto& x : arr(*r.inspect, "findings"))
      if (str(x, "verdict") == "WARN") others.push_back("log: " + str(x, "check") + ": " + str(x, "message") + ".");
  // The exports have no result the report reads: only the manifest tells how they went.
  if (const auto e = failed_run(r, "export", "export", "export files"))
    fails.push_back("export: " + e->why + " (the other tools' files in the folder are not this run's).");
  for (const auto* c : {&r.accel, &r.gyro})
    if (*c && num(**c, "reduced_chi2") > 9.0)  // residuals beyond 3x the white noise: worth a look
      notes.push_back("Note: " + std::string(c == &r.accel ? "accelerometer" : "gyro") +
                      f(" calibration: the residuals scatter %.1f times the white noise; its σ are widened by as "
                        "much (docs/calibration.md).",
                        std::sqrt(num(**c, "reduced_chi2"))));
  // The stages' own absences are on their lines above; the alignment's side files are missed only
  // beside an alignment.
  for (const auto& m : missing)
    if (r.alignment && (m.rfind("preprocessing", 0) == 0 || m.rfind("log inspection", 0) == 0))
      others.push_back("left out: " + m + ".");
  fails.insert(fails.end(), others.begin(), others.end());
  fails.insert(fails.end(), notes.begin(), notes.end());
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
