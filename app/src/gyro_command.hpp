#pragma once
// Private: `inswb calibrate gyro` (docs/calibration.md "Gyroscope").
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "input_options.hpp"

namespace inswb::app::detail {

struct GyroArgs {
  InputArgs input;  // every option but LOG, shared by all logs
  SiteArgs site;
  std::vector<std::string> logs;
  std::string plan, accel_calibration, out_dir;
  std::string accel_log, accel_columns;  // no plan: the accelerometer triad from a second file
  std::optional<double> guard_s, threshold, min_rest_s, min_initial_rest_s;
  bool robust = false;
};

/// With a plan: the EVO-20M runs.
int run_gyro_table(const GyroArgs& a, std::ostream& out, std::ostream& err);
/// Without a plan: imu_tk-style static poses and the rotations between them.
int run_gyro_poses(const GyroArgs& a, std::ostream& out, std::ostream& err);

}  // namespace inswb::app::detail
