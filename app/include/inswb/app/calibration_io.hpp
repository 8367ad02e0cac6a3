#pragma once
// Reading accel_calibration.json / gyro_calibration.json back into the devices type that every
// stage consumes (align never sees JSON or Ceres).
#include <filesystem>

#include <inswb/devices/error_model.hpp>

namespace inswb::app {

struct LoadedCalibration {
  bool accelerometer = true;        // else gyro
  bool counts_input = false;        // the calibration maps raw counts
  TriadModel model;                 // bias, scale factor, misalignment, sensitivity
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();  // K as written in the file
};

/// InputError (file and reason) for a file that is not an inswb calibration of schema 1.
LoadedCalibration load_calibration(const std::filesystem::path& path);

}  // namespace inswb::app
