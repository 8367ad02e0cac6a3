#pragma once
// Gyro calibration without a table (docs/calibration.md "Gyroscope without a table"; the method
// of Tedaldi, Pretto & Menegatti, ICRA 2014, written afresh): the bias from the initial rest, then
// scale factor and misalignment fitted so that integrating the corrected rates through each
// motion between consecutive static poses turns the gravity direction seen by the calibrated
// accelerometers at one pose into the one seen at the next.
#include <Eigen/Core>
#include <inswb/calib/accel_calibration.hpp>
#include <inswb/calib/gyro_calibration.hpp>
#include <inswb/calib/static_detection.hpp>
#include <inswb/devices/error_model.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::calib {

struct GyroPosesOptions {
  TriadModel accel;          // the accelerometer calibration (log units → m/s²)
  double sensitivity = 1.0;  // nominal gyro counts per rad/s (1 for SI logs)
  double lat_rad = 0.0;
  double min_initial_rest_s = 5.0;  // the first pose is the bias rest
  bool robust = false;
};

struct GyroPoseFit {
  std::size_t from = 0, to = 0;  // pose indices
  double rotation_rad = 0.0;     // how far the motion turned the IMU
  double residual_rad = 0.0;     // angle between the measured and predicted gravity direction
  double before_rad = 0.0;       // the same with the nominal model (bias from the rest)
  double sigma_rad = 0.0;
};

struct GyroPoseCalibration {
  TriadModel model;
  Eigen::Matrix<double, kGyroParams, kGyroParams> covariance = Eigen::Matrix<double, kGyroParams, kGyroParams>::Zero();
  Eigen::Matrix<double, kGyroParams, 1> sigma = Eigen::Matrix<double, kGyroParams, 1>::Zero();
  std::vector<GyroPoseFit> motions;
  double initial_rest_s = 0.0;
  double earth_rate_removed_rad_s = 0.0;  // the vertical Earth-rate part taken out of the rest
  double residual_rms_rad = 0.0, residual_rms_before_rad = 0.0, reduced_chi2 = 0.0, condition_number = 0.0;
  std::string solver;
  SolveStatus status;
};

/// `log` holds both triads (gyro rates or counts, accelerometer in the units `accel` maps);
/// `poses` are its static intervals in time order, the first being the initial rest.
GyroPoseCalibration calibrate_gyro_poses(const ImuLog& log, const std::vector<StaticInterval>& poses,
                                         const GyroPosesOptions& options);

/// The nominal scale of a raw-counts gyro from the pose session itself, when no profile gives it:
/// for each motion between two rests that turns gravity by more than 20°, the integrated
/// |u − b| (b: the first rest's mean) over the angle between the calibrated gravity directions;
/// the median of those ratios. A rotation not perpendicular to gravity turns it by less than its
/// own angle, so N comes out high by up to a few %, which the fitted scale factors absorb.
/// std::nullopt with fewer than two such motions.
std::optional<double> gyro_nominal_from_poses(const ImuLog& log, const std::vector<StaticInterval>& poses,
                                              const TriadModel& accel);

}  // namespace inswb::calib
