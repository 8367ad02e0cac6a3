// The key figures of a session's result files, and where the history lives by default.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <inswb/app/align_output.hpp>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/app/thermal_io.hpp>
#include <inswb/calib/confidence.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/history_store.hpp>

namespace inswb::session {
namespace {

namespace fs = std::filesystem;
using app::AlignmentRecord;
using app::NoiseAxisRecord;
using app::NoiseRecord;
using app::NoiseTermRecord;
const char* kAxes[] = {"x", "y", "z"};

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// bias, scale factor (and the accelerometer's three, the gyro's six angles) with their σ, in SI.
void calibration_figures(const TriadCalibration& c, const std::string& stage, const char* unit,
                         std::vector<HistoryFigure>& out) {
  const Eigen::Vector3d bias = c.bias_si(), bias_sigma = c.bias_sigma_si();
  for (int a = 0; a < 3; ++a) {
    out.push_back({stage, std::string("bias_") + kAxes[a], unit, bias[a], bias_sigma[a]});
    out.push_back(
        {stage, std::string("scale_factor_") + kAxes[a], "1", c.model.scale_factor[a], c.scale_factor_sigma[a]});
  }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      if (r == k || (c.triad == Triad::kAccel && k > r)) continue;  // the accelerometer defines the body frame
      out.push_back({stage, std::string("misalignment_") + kAxes[r] + kAxes[k], "rad", c.model.misalignment(r, k),
                     c.misalignment_sigma(r, k)});
    }
}

// The figures' σ is 1σ whatever the level of the file's bounds: half their width over the level's
// z (two_sided_z; 1 at the default), so that sessions at different levels scatter alike.
void noise_figures(const NoiseRecord& n, std::vector<HistoryFigure>& out) {
  const double z = calib::two_sided_z(n.confidence);
  for (const NoiseAxisRecord& a : n.axes)
    for (const auto& [term, t] :
         {std::pair<const char*, const NoiseTermRecord&>{"white", a.white}, {"bias_instability", a.bias_instability}}) {
      // An unresolved term enters through its upper bound, flagged as such.
      const bool resolved = t.identifiable;
      out.push_back({"allan", a.axis + "." + term, t.unit, resolved ? t.value : t.hi,
                     resolved ? 0.5 * (t.hi - t.lo) / z : 0.0, !resolved});
    }
}

void alignment_figures(const AlignmentRecord& al, std::vector<HistoryFigure>& out) {
  out.push_back({"align", "roll", "rad", al.roll_rad, al.roll_sigma_rad});
  out.push_back({"align", "pitch", "rad", al.pitch_rad, al.pitch_sigma_rad});
  if (al.yaw_rad)
    out.push_back({"align", "yaw", "rad", *al.yaw_rad, al.yaw_sigma_rad.value_or(0.0)});  // levelled: none
  for (int a = 0; a < 3; ++a)
    out.push_back(
        {"align", std::string("gyro_bias_") + kAxes[a], "rad/s", al.gyro_bias_rad_s[a], al.gyro_bias_sigma_rad_s[a]});
}

// One parameter of a triad of thermal_calibration.json. Read here rather than through thermal_io's
// parse_thermal_calibration, which gives the compensation at T_ref but not the slope's σ.
struct ThermalParameter {
  std::string name, unit;
  bool determined = false;
  std::vector<double> coeffs;
  std::vector<std::vector<double>> covariance;
};

struct ThermalTriad {
  std::string sensor;  // "accelerometer", "gyro"
  double t_ref_degC = 0.0, t_min_degC = 0.0, t_max_degC = 0.0;
  std::vector<ThermalParameter> parameters;
};

std::vector<ThermalTriad> thermal_triads(const fs::path& file) {
  const nlohmann::json j = app::read_json_file(file);
  std::vector<ThermalTriad> out;
  try {
    if (!app::is_thermal_calibration(j)) throw InputError(file.string(), 0, 0, "not a thermal_calibration.json");
    for (const nlohmann::json& t : j.at("triads")) {
      ThermalTriad& x = out.emplace_back();
      x.sensor = t.at("sensor").get<std::string>();
      x.t_ref_degC = t.at("t_ref_degC").get<double>();
      x.t_min_degC = t.at("valid_range_degC").at(0).get<double>();
      x.t_max_degC = t.at("valid_range_degC").at(1).get<double>();
      for (const nlohmann::json& p : t.at("parameters"))
        x.parameters.push_back({p.at("name").get<std::string>(), p.at("unit").get<std::string>(),
                                p.at("determined").get<bool>(), p.at("coefficients").get<std::vector<double>>(),
                                p.at("covariance").get<std::vector<std::vector<double>>>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), 0, 0, std::string("not an inswb thermal calibration: ") + e.what());
  }
  return out;
}

double sigma_of(const ThermalParameter& p, std::size_t k) {
  const double var = k < p.covariance.size() && k < p.covariance[k].size() ? p.covariance[k][k] : 0.0;
  return std::sqrt(std::max(0.0, var));
}

// Per triad and parameter the value at T_ref and the first-order coefficient (the slope at T_ref)
// with their 1σ, and the model's T_ref and valid range. A parameter of order 0 has no slope: none
// is recorded (a 0 ± 0 would claim a measured flat line); one not determined records nothing.
void thermal_figures(const fs::path& file, std::vector<HistoryFigure>& out) {
  for (const ThermalTriad& t : thermal_triads(file)) {
    const std::string triad = t.sensor == "accelerometer" ? "accel" : t.sensor;
    for (const ThermalParameter& p : t.parameters) {
      if (!p.determined || p.coeffs.empty()) continue;
      const std::string name = triad + "." + p.name;
      out.push_back({"thermal", name + ".at_tref", p.unit, p.coeffs[0], sigma_of(p, 0)});
      if (p.coeffs.size() > 1)
        out.push_back({"thermal", name + ".slope_per_degC", p.unit + "/degC", p.coeffs[1], sigma_of(p, 1)});
    }
    out.push_back({"thermal", triad + ".t_ref_degC", "degC", t.t_ref_degC, 0.0});
    out.push_back({"thermal", triad + ".t_min_degC", "degC", t.t_min_degC, 0.0});
    out.push_back({"thermal", triad + ".t_max_degC", "degC", t.t_max_degC, 0.0});
  }
}

}  // namespace

std::vector<std::string> thermal_models_of(const fs::path& file) {
  std::vector<std::string> out;
  for (const ThermalTriad& t : thermal_triads(file)) out.push_back(t.sensor);
  return out;
}

fs::path default_history_path() {
  if (const char* p = std::getenv("INSWB_HISTORY_DB"); p && *p) return p;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return fs::path(x) / "inswb/history.sqlite";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".local/share/inswb/history.sqlite";
  return "inswb-history.sqlite";
}

std::vector<HistoryFigure> figures_of(const fs::path& dir) {
  std::vector<HistoryFigure> out;
  if (const fs::path a = dir / app::files::kAccelCalibration; present(a))
    calibration_figures(app::load_calibration(a), "accel", "m/s^2", out);
  if (const fs::path g = dir / app::files::kGyroCalibration; present(g))
    calibration_figures(app::load_calibration(g), "gyro", "rad/s", out);
  if (const fs::path t = dir / app::files::kThermalCalibration; present(t)) thermal_figures(t, out);
  if (const fs::path n = dir / app::files::kNoise; present(n)) noise_figures(app::load_noise(n), out);
  if (const fs::path al = dir / app::files::kAlignment; present(al)) alignment_figures(app::load_alignment(al), out);
  return out;
}

}  // namespace inswb::session
