// The key figures of a session's result files, and where the history lives by default.
#include <cstdlib>

#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>

#include "history.hpp"

namespace inswb::app::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kAxes[] = {"x", "y", "z"};

std::optional<json> result(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  return read_json_file(p);
}

// bias, scale factor (and the accelerometer's three, the gyro's six angles) with their σ, in SI.
void calibration_figures(const json& j, const std::string& stage, const char* unit, std::vector<HistoryFigure>& out) {
  const double n = j.value("input_unit", std::string()) == "counts"
                       ? j.value(stage == "accel" ? "sensitivity_counts_per_mps2" : "sensitivity_counts_per_rad_s", 1.0)
                       : 1.0;
  for (int a = 0; a < 3; ++a) {
    out.push_back({stage, std::string("bias_") + kAxes[a], unit, j.at("bias").at(a).get<double>() / n, j.at("sigma").at("bias").at(a).get<double>() / n});
    out.push_back({stage, std::string("scale_factor_") + kAxes[a], "1", j.at("scale_factor").at(a).get<double>(),
                   j.at("sigma").at("scale_factor").at(a).get<double>()});
  }
  const json& m = j.at("misalignment");
  const json& sm = j.at("sigma").at("misalignment");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      if (r == c || (stage == "accel" && c > r)) continue;
      const std::string key = std::string(kAxes[r]) + kAxes[c];
      const double sigma = sm.is_object() ? sm.value(key, 0.0) : sm.at(r).at(c).get<double>();
      out.push_back({stage, "misalignment_" + key, "rad", m.at(r).at(c).get<double>(), sigma});
    }
}

void noise_figures(const json& j, std::vector<HistoryFigure>& out) {
  for (const auto& [axis, a] : j.at("axes").items())
    for (const char* term : {"white", "bias_instability"}) {
      const json& t = a.at("terms").at(term);
      const bool resolved = t.value("identifiable", true);
      // An unresolved term enters through its upper bound, flagged as such.
      out.push_back({"allan", axis + "." + term, t.value("unit", std::string()), t.at(resolved ? "value" : "hi").get<double>(),
                     resolved ? 0.5 * (t.value("hi", 0.0) - t.value("lo", 0.0)) : 0.0, !resolved});
    }
}

void alignment_figures(const json& j, std::vector<HistoryFigure>& out) {
  for (const char* e : {"roll", "pitch", "yaw"}) {
    const json& value = j.at(std::string(e) + "_deg");
    if (value.is_null()) continue;  // levelled: no heading was determined, so none is recorded
    out.push_back({"align", e, "rad", units::deg_to_rad(value.get<double>()),
                   units::deg_to_rad(j.at("sigma_deg").at(e).get<double>())});
  }
  const json& f = j.at("fine");
  for (int a = 0; a < 3; ++a)
    out.push_back({"align", std::string("gyro_bias_") + kAxes[a], "rad/s", f.at("gyro_bias").at(a).get<double>(), f.at("gyro_bias_sigma").at(a).get<double>()});
}

}  // namespace

fs::path default_history_path() {
  if (const char* p = std::getenv("INSWB_HISTORY_DB"); p && *p) return p;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return fs::path(x) / "inswb/history.sqlite";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".local/share/inswb/history.sqlite";
  return "inswb-history.sqlite";
}

std::vector<HistoryFigure> figures_of(const fs::path& dir) {
  std::vector<HistoryFigure> out;
  try {
    if (const auto a = result(dir / "accel_calibration.json")) calibration_figures(*a, "accel", "m/s^2", out);
    if (const auto g = result(dir / "gyro_calibration.json")) calibration_figures(*g, "gyro", "rad/s", out);
    if (const auto n = result(dir / "noise.json")) noise_figures(*n, out);
    if (const auto al = result(dir / "alignment.json")) alignment_figures(*al, out);
  } catch (const json::exception& e) {
    throw InputError(dir.string(), 0, 0, std::string("a result file is not what inswb writes: ") + e.what());
  }
  return out;
}

}  // namespace inswb::app::detail
