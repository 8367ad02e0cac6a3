#pragma once
// A device profile: what the spec sheet and the data sheet say about an IMU model. Parsed from
// YAML in app/ (docs/profiles.md); every value here is SI, 0 meaning "not stated".
#include <Eigen/Core>
#include <inswb/devices/grade.hpp>
#include <inswb/devices/imu_log.hpp>
#include <optional>
#include <string>

namespace inswb {

/// Spec-sheet noise and bias figures (1σ), SI.
struct NoiseSpec {
  double gyro_arw = 0.0;                  // rad/s/√Hz
  double gyro_bias_instability = 0.0;     // rad/s
  double gyro_rate_random_walk = 0.0;     // rad/s²/√Hz
  double gyro_bias_repeatability = 0.0;   // rad/s, turn-on bias
  double accel_vrw = 0.0;                 // m/s²/√Hz
  double accel_bias_instability = 0.0;    // m/s²
  double accel_rate_random_walk = 0.0;    // m/s³/√Hz
  double accel_bias_repeatability = 0.0;  // m/s², turn-on bias
};

struct TriadNominal {
  Signal output = Signal::kRate;
  double sensitivity = 1.0;                                 // counts per SI unit when output is kCounts
  Eigen::Vector3d offset_counts = Eigen::Vector3d::Zero();  // zero-input output, sensor axes
  double range = 0.0;                                       // full scale [rad/s or m/s²], 0 unknown
};

struct DeviceProfile {
  std::string id;                                       // file stem, e.g. "imu500"
  std::string name;                                     // human name
  std::optional<Grade> grade;                           // absent when the profile names none
  double rate_hz = 0.0;                                 // nominal output rate
  Eigen::Matrix3d C_s_b = Eigen::Matrix3d::Identity();  // sensor axes -> body FRD
  bool axes_declared = false;  // the profile gave `axes` or `C_s_b` (else a format's own axes apply: ROS REP-103)
  TriadNominal gyro;
  TriadNominal accel;
  NoiseSpec spec;
};

/// The nominal SI value of a raw triad output (profile offset and sensitivity), sensor axes.
Eigen::Vector3d nominal_si(const TriadNominal& nominal, const Eigen::Vector3d& counts_s);

}  // namespace inswb
