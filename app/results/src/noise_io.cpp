#include <inswb/app/noise_io.hpp>

#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>


namespace inswb::app {
namespace {

align::MeasuredTerm term_of(const nlohmann::json& terms, const char* name) {
  const nlohmann::json& t = terms.at(name);
  align::MeasuredTerm m;
  m.value = t.at("value").get<double>();
  m.identifiable = t.value("identifiable", true);
  m.hi = m.identifiable ? t.value("hi", m.value) : t.at("hi").get<double>();
  return m;
}

}  // namespace

align::MeasuredNoise load_noise_file(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  try {
    if (j.at("schema_version").get<int>() != 1) throw InputError(path, 0, 0, "schema_version must be 1");
    const nlohmann::json& axes = j.at("axes");
    align::MeasuredNoise n;
    for (const Triad triad : {Triad::kGyro, Triad::kAccel})
      for (const char* axis : {"_x", "_y", "_z"}) {
        const std::string key = std::string(triad == Triad::kGyro ? "gyro" : "accel") + axis;
        if (!axes.contains(key)) continue;
        const nlohmann::json& terms = axes.at(key).at("terms");
        n.axes.push_back({triad, term_of(terms, "white"), term_of(terms, "bias_instability")});
      }
    return n;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, std::string("not an inswb noise.json: ") + e.what());
  }
}

align::UnitRepeatability load_unit_history(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  try {
    if (j.at("schema_version").get<int>() != 1) throw InputError(path, 0, 0, "schema_version must be 1");
    const nlohmann::json& p = j.at("parameters");
    align::UnitRepeatability u;
    for (const Triad t : {Triad::kGyro, Triad::kAccel}) {
      double r2 = 0.0, hi2 = 0.0;
      std::size_t n = 0;
      bool all = true;
      for (const char* axis : {"x", "y", "z"}) {
        const std::string key = std::string(t == Triad::kGyro ? "gyro" : "accel") + ".bias_" + axis;
        if (!p.contains(key) || !p.at(key).at("repeatability_hi").is_number()) {
          all = false;
          break;
        }
        r2 += std::pow(p.at(key).at("repeatability").get<double>(), 2) / 3.0;
        hi2 += std::pow(p.at(key).at("repeatability_hi").get<double>(), 2) / 3.0;
        n = p.at(key).at("n").get<std::size_t>();
      }
      if (!all) continue;
      (t == Triad::kGyro ? u.gyro_bias : u.accel_bias) = std::sqrt(r2);
      (t == Triad::kGyro ? u.gyro_bias_hi : u.accel_bias_hi) = std::sqrt(hi2);
      (t == Triad::kGyro ? u.gyro_sessions : u.accel_sessions) = n;
    }
    return u;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, std::string("not the output of inswb history --json: ") + e.what());
  }
}

}  // namespace inswb::app
