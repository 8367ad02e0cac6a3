#pragma once
// What a static alignment can achieve (notes/alignment-limits.md; Titterton & Weston 2004, ch. 10;
// Jiang 1998): with E/N the residual sensor errors resolved in n, Ω the Earth rate, L the latitude,
// g gravity and T the averaging time,
//   levelling σ = √((∇/g)² + (VRW/(g√T))²)
//   heading σ   = √((ε_E/(Ω cos L))² + ((∇_E/g) tan L)² + (ARW/(Ω cos L √T))²)
// A static base cannot observe ε_E, ∇_E, ∇_N: no filter beats these numbers.
#include <inswb/align/fine.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>
#include <string>
#include <vector>

namespace inswb::align {

struct FeasibilityInput {
  double lat_rad = 0.0;
  double g_mps2 = units::kStandardGravity;  // set to the local gravity
  double gyro_bias = 0.0;                   // residual east gyro bias, 1σ [rad/s]
  double arw = 0.0;                         // [rad/s/√Hz]
  double accel_bias = 0.0;                  // residual horizontal accelerometer bias, 1σ [m/s²]
  double vrw = 0.0;                         // [m/s²/√Hz]
};

struct Feasibility {
  bool heading_observable = true;
  std::string reason;  // why not, when not
  std::vector<double> time_s;
  std::vector<double> level_sigma_rad;  // at each time
  std::vector<double> heading_sigma_rad;
  double heading_bias_floor_rad = 0.0;  // the T → ∞ limit
  double crossover_s = 0.0;             // T* = (ARW/ε)²: past it, waiting longer buys little
};

/// Heading is declared unobservable when the bias term alone exceeds 10° (the gyros cannot find
/// north: ε ≳ 0.17 Ω cos L) or when |L| > 89° (cos L < 0.0175).
Feasibility predict_alignment(const FeasibilityInput& in, const std::vector<double>& time_s);

/// The predicted limits of a fine model at the site, at `times_s`.
Feasibility predict(const FineModel& model, const SiteReference& site, std::vector<double> times_s);

}  // namespace inswb::align
