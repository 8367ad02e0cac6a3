#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/align/feasibility.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>
#include <string>

namespace inswb::align {

Feasibility predict_alignment(const FeasibilityInput& in, const std::vector<double>& times) {
  const double kOmega = earth_rate_rad_s();
  constexpr double kUnobservable = units::deg_to_rad(10.0);
  constexpr double kPoleLat = units::deg_to_rad(89.0);
  Feasibility f;
  f.time_s = times;
  const double horizontal = kOmega * std::cos(in.lat_rad);
  const double tilt_bias = in.accel_bias / in.g_mps2;
  f.heading_bias_floor_rad =
      horizontal > 0.0 ? std::hypot(in.gyro_bias / horizontal, tilt_bias * std::tan(in.lat_rad)) : INFINITY;
  f.crossover_s = in.gyro_bias > 0.0 ? (in.arw / in.gyro_bias) * (in.arw / in.gyro_bias) : INFINITY;
  for (double T : times) {
    f.level_sigma_rad.push_back(std::hypot(tilt_bias, in.vrw / (in.g_mps2 * std::sqrt(T))));
    f.heading_sigma_rad.push_back(
        horizontal > 0.0 ? std::hypot(f.heading_bias_floor_rad, in.arw / (horizontal * std::sqrt(T))) : INFINITY);
  }
  if (std::abs(in.lat_rad) > kPoleLat) {
    f.heading_observable = false;
    f.reason = "latitude beyond 89 deg: the horizontal Earth rate (Omega cos L) is too small to define north";
  } else if (horizontal > 0.0 && in.gyro_bias / horizontal > kUnobservable) {
    f.heading_observable = false;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", in.gyro_bias / horizontal * 57.29577951308232);
    f.reason = std::string("the gyro bias alone gives a heading error of ") + buf +
               " deg (more than 10 deg): these gyros cannot find north (use a magnetometer, GNSS or a dual antenna)";
  }
  return f;
}

Feasibility predict(const FineModel& m, const SiteReference& site, std::vector<double> times) {
  for (double& t : times) t = std::max(t, 1e-3);
  FeasibilityInput fi;
  fi.lat_rad = site.position.lat_rad;
  fi.g_mps2 = site.g_mps2;
  fi.gyro_bias = m.gyro.bias_sigma;
  fi.arw = m.gyro.white;
  fi.accel_bias = m.accel.bias_sigma;
  fi.vrw = m.accel.white;
  return predict_alignment(fi, times);
}

}  // namespace inswb::align
