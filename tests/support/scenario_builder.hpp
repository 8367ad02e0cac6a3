#pragma once
// A simulated session for the tests, written as what it differs in from SimulationConfig's defaults
// (the GTSAM Scenario idea, STYLE.md 4.8):
//   ScenarioBuilder().at_rate_hz(100).static_for_s(300).at_site_deg(23.0).attitude_deg(1.5, -0.8, 75)
//       .gyro_arw_deg_rth(0.007).accel_vrw_mps_rth(0.0288).seed(7).config()
// Each call sets the field its name gives, in the unit its name gives, converted by the units::
// function a hand-built config calls: a built config equals the hand-built one bit for bit. A field
// a single test sets (vibration, outliers, counts output, the flicker band) is set on config()'s
// result.
#include <Eigen/Core>
#include <cstdint>
#include <inswb/devices/error_model.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/motion.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

namespace inswb::testsupport {

class ScenarioBuilder {
 public:
  ScenarioBuilder& seed(std::uint64_t seed) {
    config_.seed = seed;
    return *this;
  }
  ScenarioBuilder& at_rate_hz(double rate_hz) {
    config_.rate_hz = rate_hz;
    return *this;
  }

  /// At rest at the attitude for `duration_s` (no motion segments).
  ScenarioBuilder& static_for_s(double duration_s) {
    config_.motion.segments.clear();
    config_.duration_s = duration_s;
    return *this;
  }
  /// The motion, its start attitude with it; `duration_s` 0: the motion's own length.
  ScenarioBuilder& moving(const Motion& motion, double duration_s = 0.0) {
    config_.motion = motion;
    config_.duration_s = duration_s;
    return *this;
  }

  ScenarioBuilder& at_site(const Geodetic& site) {
    config_.site = site;
    return *this;
  }
  ScenarioBuilder& at_site_deg(double lat_deg, double lon_deg = 0.0, double h_m = 0.0) {
    return at_site({units::deg_to_rad(lat_deg), units::deg_to_rad(lon_deg), h_m});
  }

  /// The body's attitude in NED at the start (motion.C_b_n0).
  ScenarioBuilder& attitude(const EulerZyx& euler_nb) {
    config_.motion.C_b_n0 = C_b_n_from_euler(euler_nb);
    return *this;
  }
  ScenarioBuilder& attitude_deg(double roll_deg, double pitch_deg, double yaw_deg) {
    return attitude({units::deg_to_rad(roll_deg), units::deg_to_rad(pitch_deg), units::deg_to_rad(yaw_deg)});
  }

  // The noise processes (TriadNoise, the IEEE Std 952 terms).
  ScenarioBuilder& gyro_white(double rad_s_rthz) {
    config_.gyro_noise.white = rad_s_rthz;
    return *this;
  }
  ScenarioBuilder& accel_white(double mps2_rthz) {
    config_.accel_noise.white = mps2_rthz;
    return *this;
  }
  ScenarioBuilder& gyro_arw_deg_rth(double deg_rth) { return gyro_white(units::deg_rth_to_rad_s_rthz(deg_rth)); }
  ScenarioBuilder& accel_vrw_mps_rth(double mps_rth) { return accel_white(units::mps_rth_to_mps2_rthz(mps_rth)); }
  ScenarioBuilder& gyro_bias_instability(double rad_s) {
    config_.gyro_noise.bias_instability = rad_s;
    return *this;
  }
  ScenarioBuilder& accel_bias_instability(double mps2) {
    config_.accel_noise.bias_instability = mps2;
    return *this;
  }
  ScenarioBuilder& gyro_random_walk(double rad_s2_rthz) {
    config_.gyro_noise.random_walk = rad_s2_rthz;
    return *this;
  }

  // The deterministic sensor errors (ImuCalibration, in output units).
  ScenarioBuilder& errors(const ImuCalibration& errors) {
    config_.errors = errors;
    return *this;
  }
  ScenarioBuilder& accel_errors(const TriadModel& accel) {
    config_.errors.accel = accel;
    return *this;
  }
  ScenarioBuilder& gyro_bias(const Eigen::Vector3d& rad_s) {
    config_.errors.gyro.bias = rad_s;
    return *this;
  }
  ScenarioBuilder& accel_bias(const Eigen::Vector3d& mps2) {
    config_.errors.accel.bias = mps2;
    return *this;
  }

  /// Both triads output increments (rad, m/s) instead of mean rates.
  ScenarioBuilder& increments() {
    config_.gyro_output = config_.accel_output = Signal::kIncrement;
    return *this;
  }

  SimulationConfig config() const { return config_; }

 private:
  SimulationConfig config_;
};

}  // namespace inswb::testsupport
