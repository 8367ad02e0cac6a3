#pragma once
// Reading accel_calibration.json / gyro_calibration.json back into the devices type that every
// stage consumes (align never sees JSON or Ceres).
#include <filesystem>
#include <vector>

#include <inswb/devices/error_model.hpp>
#include <inswb/devices/imu_log.hpp>

namespace inswb::app {

struct LoadedCalibration {
  bool accelerometer = true;        // else gyro
  bool counts_input = false;        // the calibration maps raw counts
  TriadModel model;                 // bias, scale factor, misalignment, sensitivity
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();  // K as written in the file
  Eigen::Vector3d bias_sigma = Eigen::Vector3d::Zero();      // 1σ, input units
  Eigen::Vector3d scale_factor_sigma = Eigen::Vector3d::Zero();
  double misalignment_sigma_rms = 0.0;                       // RMS of the misalignment angles' σ [rad]
};

/// InputError (file and reason) for a file that is not an inswb calibration of schema 1.
LoadedCalibration load_calibration(const std::filesystem::path& path);

/// x = K (u − b) for each triad a file calibrates, the log becoming SI rates. InputError for a
/// second file for one triad, a triad the log lacks, counts against SI, or increments.
/// Returns what was loaded, in the order given.
std::vector<LoadedCalibration> apply_calibrations(ImuLog& log, const std::vector<std::string>& files);

}  // namespace inswb::app
