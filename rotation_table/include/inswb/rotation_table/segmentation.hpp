#pragma once
// Matching a recorded table run to its plan (docs/table.md "Segmentation"): the log's time offset
// against the plan is found by fitting the planned |ω| profile to the measured one, then every
// planned static position, rate plateau and position turn gets its window in the log, checked
// against what the plan says it should show. Mismatches are reported, not guessed around.
#include <Eigen/Core>
#include <inswb/devices/imu_log.hpp>
#include <inswb/rotation_table/table.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::rotation_table {

struct SegmentationOptions {
  double guard_s = 1.0;          // trimmed off each end of static and plateau windows; added around turns
  double rate_tolerance = 0.05;  // |measured − planned| rate or angle, relative ...
  double rate_floor_rad_s = 0.0087266462599716;  // ... plus 0.5 °/s (nominal scale, bias unknown)
  double sensitivity = 1.0;                      // nominal counts per rad/s (1 for SI logs)
};

struct MatchedWindow {
  int segment = 0;  // index in the plan's segment list
  TableSegment::Kind kind = TableSegment::Kind::kStatic;
  double plan_begin_s = 0.0, plan_end_s = 0.0;  // plan time of the window
  double rate_rad_s = 0.0;                      // planned plateau rate; turns: the planned angle in angle_rad
  double angle_rad = 0.0;
  std::size_t begin = 0, end = 0;                             // log samples [begin, end)
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();        // log units
  Eigen::Vector3d gyro_sigma_mean = Eigen::Vector3d::Zero();  // σ of that mean (std/√n)
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();       // log units (static windows)
};

struct RunSegmentation {
  double offset_s = 0.0;           // log time (from its first sample) = plan time + offset
  double profile_rms_rad_s = 0.0;  // misfit of the planned |ω| profile at that offset
  std::vector<MatchedWindow> windows;
  std::vector<std::string> mismatches;  // empty when the log matches its plan
};

/// Needs the gyro triad as rates or counts (increments are divided by their interval).
RunSegmentation segment_run(const ImuLog& log, const TableRun& plan, const SegmentationOptions& options = {});

/// ∫ ω_nb_b dt and ∫ C_n_b dt over plan time [a, b] for the run (sub-steps of at most 0.02 s,
/// accurate at any rate), with the body attitude the plan and its mounting give.
struct WindowKinematics {
  Eigen::Vector3d dtheta_nb_b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d int_C_n_b = Eigen::Matrix3d::Zero();
};
WindowKinematics window_kinematics(const TableRun& plan, double a_s, double b_s);

/// The nominal scale of a raw-counts gyro from a table run itself, when no profile gives it: the
/// zero-rate output is the mean over the run's leading rest (a run starts at rest), and
/// N = |u − u_rest| at the plan's fastest plateau / that plateau's rate, read as the quantile of
/// |u − u_rest| that falls inside the time the plan spends there. The fit then refines the scale
/// factors relative to N. std::nullopt when the plan has no rate plateau or the log is too short.
struct GyroNominalFromRun {
  double sensitivity = 1.0;                          // counts per rad/s
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // counts
};
std::optional<GyroNominalFromRun> gyro_nominal_from_run(const ImuLog& log, const TableRun& plan);

}  // namespace inswb::rotation_table
