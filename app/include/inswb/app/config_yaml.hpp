#pragma once
// Human-written YAML -> typed structs (docs/profiles.md, docs/scenarios.md). Keys carry their
// units and are converted to SI here; unknown keys are errors that list the valid ones.
#include <filesystem>
#include <inswb/calib/accel_calibration.hpp>
#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/rotation_table/plan.hpp>
#include <string>

namespace inswb::app {

DeviceProfile load_profile(const std::filesystem::path& path);

struct SimulationOutput {
  LogFormat format = LogFormat::kCsv;
  std::string file = "imu.csv";  // relative to the output folder
  int novatel_imu = 32;          // novatel: the IMU Type whose scale factors quantize the log
  bool novatel_ascii = false;    // novatel: ASCII records instead of binary
};

struct Scenario {
  SimulationConfig config;
  SimulationOutput output;
  std::string kind;                    // static | multi_position | table
  std::filesystem::path profile_path;  // empty when none
};

Scenario load_scenario(const std::filesystem::path& path);

/// An EVO-20M session plan (docs/table.md "Plan").
rotation_table::TablePlan load_table_plan(const std::filesystem::path& path);

/// A static pose plan (docs/calibration.md): each pose's name and the body axis that points up.
std::vector<calib::PlannedPose> load_pose_plan(const std::filesystem::path& path);

}  // namespace inswb::app
