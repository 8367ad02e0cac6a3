#pragma once
// Sensor grades and what a grade alone says about a unit's turn-on biases: the one table that
// the alignment's priors and inspect's plausibility bounds both read (docs/profiles.md "Grades"
// gives the sources of every figure).
#include <inswb/devices/units.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace inswb {

enum class Grade { kNavigation, kTactical, kIndustrial, kConsumer };

/// What a grade says when nothing better (a calibration, a spec sheet, the unit's history) does.
struct GradeFigures {
  const char* name;
  /// 1σ turn-on bias, the prior of a unit no one has calibrated [rad/s, m/s²].
  double gyro_bias_sigma;
  double accel_bias_sigma;
  /// The largest zero-rate offset a datasheet of the grade allows at rest [rad/s]; inspect calls a
  /// mean rate beyond it implausible.
  double gyro_bias_limit;
  /// The relative tolerance of |f| = g at rest that the grade's accelerometer biases allow.
  double accel_bias_limit_rel;
};

namespace detail {
inline constexpr double kMicroG = units::kStandardGravity * 1e-6;
inline constexpr double kDegH = units::kDegToRad / units::kSecondsPerHour;
// Navigation, tactical, industrial: the upper half of the ranges in Groves (2013, §4.4, Tables
// 4.1–4.2). Consumer: the MEMS datasheets (InvenSense MPU-6050 ZRO ±20 °/s, accel ±50/±80 mg;
// MPU-9250 ±5 °/s, ±60/±80 mg; Bosch BMI160 ±3 °/s typ., ±40 mg; TDK ICM-20602 ±1 °/s, ±25 mg):
// 3 °/s and 40 mg as 1σ, the limits 20 °/s and 10 % of g.
inline constexpr GradeFigures kGrades[] = {
    {"navigation", 0.01 * kDegH, 100.0 * kMicroG, 0.05 * kDegH, 0.01},
    {"tactical", 10.0 * kDegH, 3000.0 * kMicroG, 10.0 * kDegH, 0.02},
    {"industrial", 100.0 * kDegH, 10000.0 * kMicroG, 0.5 * units::kDegToRad, 0.05},
    {"consumer", 3.0 * units::kDegToRad, 40000.0 * kMicroG, 20.0 * units::kDegToRad, 0.10},
};
}  // namespace detail

inline constexpr const GradeFigures& grade_figures(Grade g) { return detail::kGrades[static_cast<int>(g)]; }
inline constexpr const char* grade_name(Grade g) { return grade_figures(g).name; }

/// "navigation", "tactical", "industrial", "consumer"; nullopt for anything else.
inline std::optional<Grade> grade_from_name(std::string_view name) {
  for (int i = 0; i < 4; ++i)
    if (name == detail::kGrades[i].name) return static_cast<Grade>(i);
  return std::nullopt;
}

/// "navigation, tactical, industrial, consumer": the valid names, for the messages that refuse another.
inline std::string grade_names() {
  std::string names;
  for (const GradeFigures& g : detail::kGrades) names += (names.empty() ? "" : ", ") + std::string(g.name);
  return names;
}

}  // namespace inswb
