#pragma once
// Accelerometer calibration from static poses of unknown orientation (docs/calibration.md):
// |K (u − b)| = g at every pose, K = (N (I + S)(I + M))⁻¹ with M lower triangular (the body frame
// is defined by the triad: x_b along the x input axis, y_b in the x–y plane), 9 parameters.
#include <Eigen/Core>
#include <inswb/calib/static_detection.hpp>
#include <inswb/devices/error_model.hpp>
#include <inswb/devices/units.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::calib {

/// Parameter order of the covariance: bias x y z, scale factor x y z, M(1,0), M(2,0), M(2,1).
inline constexpr int kAccelParams = 9;
/// Where each block starts: bias, scale factor, then M(1,0), M(2,0), M(2,1).
inline constexpr int kAccelBias = 0, kAccelScale = 3, kAccelMisalignment = 6;
const char* accel_parameter_name(int i);

struct AccelCalibrationOptions {
  double g_mps2 = units::kStandardGravity;                 // set to the local gravity at the site
  double sensitivity = 1.0;                                // nominal counts per m/s² (1 for SI logs)
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();  // e.g. the profile's mid-scale offset
  bool robust = false;                                     // Huber loss on the pose residuals
};

struct SolveStatus {
  enum class Code { kOk, kNotConverged, kInsufficientData, kNumericalFailure };
  Code code = Code::kOk;
  std::string message;
  bool usable() const { return code == Code::kOk || code == Code::kNotConverged; }
};

struct PoseFit {
  double residual_mps2 = 0.0;  // |K(u − b)| − g after calibration
  double before_mps2 = 0.0;    // |(u − b0)/N| − g with the nominal model
  double sigma_mps2 = 0.0;     // the noise of the pose mean
};

struct AccelCalibration {
  TriadModel model;  // bias in log units, scale factor and misalignment dimensionless
  Eigen::Matrix<double, kAccelParams, kAccelParams> covariance =
      Eigen::Matrix<double, kAccelParams, kAccelParams>::Zero();
  Eigen::Matrix<double, kAccelParams, 1> sigma = Eigen::Matrix<double, kAccelParams, 1>::Zero();
  std::vector<PoseFit> poses;
  double residual_rms_mps2 = 0.0;
  double residual_rms_before_mps2 = 0.0;
  double reduced_chi2 = 0.0;
  double condition_number = 0.0;  // of the weighted Jacobian
  std::string solver;
  SolveStatus status;
};

/// Fits the 9 parameters to the pose means. Status kInsufficientData when fewer than 9 poses or
/// when the poses do not determine every parameter (with the axis or parameter named).
AccelCalibration calibrate_accel(const std::vector<StaticInterval>& poses, const AccelCalibrationOptions& options);

/// With known orientations (a plan, e.g. the six Ferraris poses): K (u_i − b) = g R(δ) up_i, with
/// up_i the planned up direction in b and δ the small rotation of the fixture against the triad's
/// frame (3 more parameters, reported in `fixture_rotation_rad`), three equations per pose.
struct PlannedPose {
  std::string name;
  Eigen::Vector3d up_b = Eigen::Vector3d::UnitZ();  // unit, body frame
};
struct PlannedMatch {
  std::vector<std::size_t> pose_of_interval;  // plan index for each interval used
  std::vector<std::string> problems;          // plan poses not found, intervals matching none
};
/// Matches each rest to the planned pose nearest its nominal gravity direction (within 30°).
PlannedMatch match_plan(const std::vector<StaticInterval>& intervals, const std::vector<PlannedPose>& plan,
                        const AccelCalibrationOptions& options);
AccelCalibration calibrate_accel_planned(const std::vector<StaticInterval>& poses,
                                         const std::vector<Eigen::Vector3d>& up_b,
                                         const AccelCalibrationOptions& options, Eigen::Vector3d* fixture_rotation_rad);

/// The nominal scale of a raw-counts triad from the data itself, when no profile gives it: the
/// sphere |u_i − b| = N g through the pose means, solved linearly for the offset b and N
/// (2 u_i·b + c = |u_i|², c = N²g² − |b|²; e.g. Skog & Händel, "Calibration of a MEMS inertial
/// measurement unit", XVII IMEKO 2006). The fit then refines both, so ppm are relative to N.
/// std::nullopt when the poses do not span the sphere (fewer than 4, or nearly coplanar).
struct NominalFromData {
  double sensitivity = 1.0;                          // counts per m/s²
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // counts
};
std::optional<NominalFromData> nominal_from_poses(const std::vector<StaticInterval>& poses, double g_mps2);

/// Detection and calibration together, the threshold chosen among factors 2…32 by the smallest
/// standard error of fit sqrt(SSR/(n − 9)) with at least 12 poses (cf. imu_tk's search).
struct AccelSession {
  StaticDetection detection;
  AccelCalibration calibration;
};
AccelSession calibrate_accel_auto(const ImuLog& log, const AccelCalibrationOptions& options,
                                  const StaticDetectionOptions& detection);

}  // namespace inswb::calib
