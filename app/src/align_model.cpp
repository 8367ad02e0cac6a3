#include "align_model.hpp"

#include <inswb/devices/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace inswb::app::detail {
namespace {

double rms_term(const nlohmann::json& axes, const char* triad, const char* term) {
  double s = 0.0;
  int n = 0;
  for (const char* axis : {"_x", "_y", "_z"}) {
    const std::string key = std::string(triad) + axis;
    if (!axes.contains(key)) continue;
    const double v = axes.at(key).at("terms").at(term).at("value").get<double>();
    s += v * v;
    ++n;
  }
  return n > 0 ? std::sqrt(s / n) : 0.0;
}

double rms(const Eigen::Vector3d& v) { return std::sqrt(v.squaredNorm() / 3.0); }

}  // namespace

NoiseFile load_noise_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, 0, "cannot open for reading");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("schema_version").get<int>() != 1) throw InputError(path, 0, 0, "schema_version must be 1");
    const nlohmann::json& axes = j.at("axes");
    NoiseFile n;
    n.gyro_white = rms_term(axes, "gyro", "white");
    n.gyro_bias_instability = rms_term(axes, "gyro", "bias_instability");
    n.accel_white = rms_term(axes, "accel", "white");
    n.accel_bias_instability = rms_term(axes, "accel", "bias_instability");
    return n;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, std::string("not an inswb noise.json: ") + e.what());
  }
}

align::FineModel fine_model(const ModelSources& s) {
  const NoiseSpec spec = s.profile ? s.profile->spec : NoiseSpec{};
  align::FineModel m;
  for (int triad = 0; triad < 2; ++triad) {
    const bool gyro = triad == 0;
    align::TriadErrorModel& t = gyro ? m.gyro : m.accel;
    const double white_file = s.noise ? (gyro ? s.noise->gyro_white : s.noise->accel_white) : 0.0;
    const double bi_file = s.noise ? (gyro ? s.noise->gyro_bias_instability : s.noise->accel_bias_instability) : 0.0;
    t.white = white_file > 0.0 ? white_file : (gyro ? spec.gyro_arw : spec.accel_vrw);
    t.bias_instability = bi_file > 0.0 ? bi_file : (gyro ? spec.gyro_bias_instability : spec.accel_bias_instability);
    const char* what = gyro ? "gyro" : "accelerometer";
    if (!(t.white > 0.0))
      throw InputError(std::string("no ") + what + " white noise: give --noise noise.json or a --profile with " + (gyro ? "arw_deg_rth" : "vrw"));
    const LoadedCalibration* cal = nullptr;
    for (const auto& c : s.calibrations)
      if (c.accelerometer != gyro) cal = &c;
    const double repeat = gyro ? spec.gyro_bias_repeatability : spec.accel_bias_repeatability;
    // A flicker floor B leaves the bias, at any moment, about 1.75 B off its long-run value
    // (measured on the simulator's flicker: 0.52 deg/h RMS over 240 s for B = 0.3 deg/h), and it
    // wanders within the alignment; a calibration made at another time cannot remove either.
    // 2.5 B, with the GM driving noise at τ = 300 s, made the heading σ honest over Monte Carlo
    // runs of that flicker (docs/alignment.md); B alone left it 2.2× too confident.
    const double flicker = 2.5 * t.bias_instability;
    if (cal) {
      const double sigma_cal = rms(cal->bias_sigma) / cal->model.sensitivity;
      t.bias_sigma = std::hypot(sigma_cal, flicker);
      t.scale_sigma = std::max(rms(cal->scale_factor_sigma), 1e-6);
    } else {
      t.bias_sigma = std::hypot(repeat, flicker);
    }
    if (!(t.bias_sigma > 0.0))
      throw InputError(std::string("no ") + what + " bias figure: give --noise noise.json, a calibration, or a --profile with bias_instability");
  }
  return m;
}

std::string model_source_summary(const ModelSources& s) {
  std::string r = s.noise ? "noise: noise.json" : "noise: profile spec sheet";
  bool g = false, a = false;
  for (const auto& c : s.calibrations) (c.accelerometer ? a : g) = true;
  r += g ? "; gyro bias prior: calibration σ and bias instability" : "; gyro bias prior: profile";
  r += a ? "; accelerometer bias prior: calibration σ and bias instability" : "; accelerometer bias prior: profile";
  return r;
}

}  // namespace inswb::app::detail
