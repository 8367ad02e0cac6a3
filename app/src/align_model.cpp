#include "align_model.hpp"

#include <inswb/app/json_io.hpp>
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
    const nlohmann::json& t = axes.at(key).at("terms").at(term);
    const bool resolved = t.value("identifiable", true);
    const double v = t.at(resolved ? "value" : "hi").get<double>();
    s += v * v;
    ++n;
  }
  return n > 0 ? std::sqrt(s / n) : 0.0;
}

double rms(const Eigen::Vector3d& v) { return std::sqrt(v.squaredNorm() / 3.0); }

}  // namespace

NoiseFile load_noise_file(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  try {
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

namespace {

std::string grade_of(const ModelSources& s) {
  if (!s.grade.empty()) return s.grade;
  if (s.profile && !s.profile->grade.empty()) return s.profile->grade;
  return "consumer";
}

// The bias prior of one triad and where it came from.
struct BiasPrior {
  double sigma = 0.0;
  double scale_sigma = 1e-3;
  std::string source;
};

BiasPrior bias_prior(const ModelSources& s, const align::TriadErrorModel& t, bool gyro) {
  const NoiseSpec spec = s.profile ? s.profile->spec : NoiseSpec{};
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
  BiasPrior p;
  if (cal) {
    p.sigma = std::hypot(rms(cal->bias_sigma) / cal->model.sensitivity, flicker);
    p.scale_sigma = std::max(rms(cal->scale_factor_sigma), 1e-6);
    p.source = "calibration sigma and bias instability";
  } else if (repeat > 0.0 || flicker > 0.0) {
    p.sigma = std::hypot(repeat, flicker);
    p.source = repeat > 0.0 ? "profile repeatability and bias instability" : "bias instability (2.5 B)";
  }
  if (!(p.sigma > 0.0)) {
    const std::string grade = grade_of(s);
    const align::GradeBias g = align::grade_bias(grade);
    p.sigma = gyro ? g.gyro_rad_s : g.accel_mps2;
    p.source = "typical turn-on bias of the " + grade + " grade" + (s.grade.empty() && !(s.profile && !s.profile->grade.empty())
                                                                       ? " (nothing else known: the widest; give --grade, --profile or a calibration)"
                                                                       : "");
  }
  return p;
}

}  // namespace

align::FineModel fine_model(const ModelSources& s) { return fine_model_with_sources(s).model; }

ModelWithSources fine_model_with_sources(const ModelSources& s) {
  const NoiseSpec spec = s.profile ? s.profile->spec : NoiseSpec{};
  ModelWithSources r;
  for (int triad = 0; triad < 2; ++triad) {
    const bool gyro = triad == 0;
    align::TriadErrorModel& t = gyro ? r.model.gyro : r.model.accel;
    const double white_file = s.noise ? (gyro ? s.noise->gyro_white : s.noise->accel_white) : 0.0;
    const double bi_file = s.noise ? (gyro ? s.noise->gyro_bias_instability : s.noise->accel_bias_instability) : 0.0;
    const double white_spec = gyro ? spec.gyro_arw : spec.accel_vrw;
    std::string white_source;
    if (white_file > 0.0) {
      t.white = white_file;
      white_source = "noise.json";
    } else if (white_spec > 0.0) {
      t.white = white_spec;
      white_source = "profile spec sheet";
    } else if (s.log_noise) {
      t.white = rms(gyro ? s.log_noise->gyro_white : s.log_noise->accel_white);
      white_source = "estimated from the log itself (first differences)";
    }
    t.bias_instability = bi_file > 0.0 ? bi_file : (gyro ? spec.gyro_bias_instability : spec.accel_bias_instability);
    const char* what = gyro ? "gyro" : "accelerometer";
    if (!(t.white > 0.0))
      throw InputError(std::string("no ") + what + " white noise: give --noise noise.json or a --profile with " + (gyro ? "arw_deg_rth" : "vrw"));
    const BiasPrior p = bias_prior(s, t, gyro);
    t.bias_sigma = p.sigma;
    t.scale_sigma = p.scale_sigma;
    (gyro ? r.gyro_white_source : r.accel_white_source) = white_source;
    (gyro ? r.gyro_bias_source : r.accel_bias_source) = p.source;
  }
  return r;
}

std::string model_source_summary(const ModelWithSources& m) {
  return "gyro white noise: " + m.gyro_white_source + "; accelerometer white noise: " + m.accel_white_source +
         "; gyro bias prior: " + m.gyro_bias_source + "; accelerometer bias prior: " + m.accel_bias_source;
}

}  // namespace inswb::app::detail
