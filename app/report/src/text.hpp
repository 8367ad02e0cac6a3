#pragma once
// Private: the report's number formatting (locale-independent, so both outputs are the same bytes
// for the same results) and the units labs quote.
#include <cmath>
#include <cstdio>
#include <inswb/devices/units.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace inswb::report::detail {

inline constexpr double kRadToDeg = units::kRadToDeg, kRadSToDegH = units::rad_s_to_deg_h(1.0),
                        kMps2ToUg = units::mps2_to_ug(1.0), kRadToArcsec = units::rad_to_arcsec(1.0);

inline std::string f(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

/// The number at `key`, NaN when absent or not a number.
inline double num(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

/// The string at `key`, `fallback` when absent or not a string: page 1 reads every file it is given.
inline std::string str(const nlohmann::json& j, const char* key, const std::string& fallback = "") {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
}

/// The array at `key`, an empty one when absent or not an array.
inline const nlohmann::json& arr(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kEmpty = nlohmann::json::array();
  return j.is_object() && j.contains(key) && j[key].is_array() ? j[key] : kEmpty;
}

/// "68 %", "95 %": the level of noise.json's χ² bounds (68.27 % when the file predates the key).
inline std::string level_text(const nlohmann::json& noise) {
  const double c = num(noise, "confidence");
  return f("%.0f %%", std::isfinite(c) ? 100.0 * c : 68.27);
}

/// A noise term of noise.json in the units labs quote, with its bounds; '<' for an upper bound.
std::string term_text(const nlohmann::json& term, const std::string& name, bool gyro);

}  // namespace inswb::report::detail
