#pragma once
// Unit conversions at the edges (CLI, YAML keys, readers, reports). Algorithms work in SI only.
#include <cmath>

namespace inswb::units {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kArcsecToRad = kDegToRad / 3600.0;
// Standard gravity g0 (CGPM 1901, exact); it converts g, mg and µg, never the local gravity.
inline constexpr double kStandardGravity = 9.80665;
inline constexpr double kSecondsPerHour = 3600.0;

constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }
constexpr double rad_to_deg(double rad) { return rad * kRadToDeg; }
constexpr double arcsec_to_rad(double arcsec) { return arcsec * kArcsecToRad; }
constexpr double rad_to_arcsec(double rad) { return rad / kArcsecToRad; }

// Rates.
constexpr double deg_s_to_rad_s(double v) { return v * kDegToRad; }
constexpr double deg_h_to_rad_s(double v) { return v * kDegToRad / kSecondsPerHour; }
constexpr double rad_s_to_deg_h(double v) { return v * kRadToDeg * kSecondsPerHour; }

// Specific force.
constexpr double g_to_mps2(double v) { return v * kStandardGravity; }
constexpr double mg_to_mps2(double v) { return v * 1e-3 * kStandardGravity; }
constexpr double ug_to_mps2(double v) { return v * 1e-6 * kStandardGravity; }
constexpr double mps2_to_ug(double v) { return v / (1e-6 * kStandardGravity); }
constexpr double mps2_to_mg(double v) { return v / (1e-3 * kStandardGravity); }

// Noise densities: ARW deg/√h -> rad/s/√Hz (1 deg/√h = (π/180)/60 rad/√s).
constexpr double deg_rth_to_rad_s_rthz(double v) { return v * kDegToRad / 60.0; }
constexpr double rad_s_rthz_to_deg_rth(double v) { return v * kRadToDeg * 60.0; }
// VRW (m/s)/√h -> m/s²/√Hz.
constexpr double mps_rth_to_mps2_rthz(double v) { return v / 60.0; }
constexpr double mps2_rthz_to_mps_rth(double v) { return v * 60.0; }
// VRW µg/√Hz -> m/s²/√Hz.
constexpr double ug_rthz_to_mps2_rthz(double v) { return ug_to_mps2(v); }
// Rate random walk deg/h/√h -> rad/s²/√Hz (1 deg/h/√h = (π/180)/3600/60 rad/s/√s).
constexpr double deg_h_rth_to_rad_s2_rthz(double v) { return v * kDegToRad / kSecondsPerHour / 60.0; }

// Time.
inline constexpr double kNsPerS = 1e9;
constexpr double ns_to_s(long long t_ns) { return static_cast<double>(t_ns) * 1e-9; }

}  // namespace inswb::units
