#pragma once
// Gyro calibration on the EVO-20M rate table (docs/calibration.md "Gyroscope on the table"): the
// mean output of every matched window (static position, rate plateau, position turn with its
// static margins) is ū = N (I + S)(I + M) ω̄ + b with ω̄ = (∫ω_nb_b dt + ∫C_n_b dt · Rz(δα)ᵀ ω_ie_n)/T
// known from the plan, the site's Earth rate and the table's zero azimuth (δα fitted when the plan
// lacks it). Ceres fits b (3), S (3) and the full misalignment M (6) in the accelerometer-defined
// body frame: the calibrated accelerometers give the table axis in b for every run.
#include <Eigen/Core>
#include <inswb/calib/accel_calibration.hpp>
#include <inswb/devices/error_model.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/rotation_table/segmentation.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::calib {

/// Parameter order: bias x y z, scale factor x y z, M(0,1) M(0,2) M(1,0) M(1,2) M(2,0) M(2,1).
inline constexpr int kGyroParams = 12;
/// Where each block starts in the parameter vector and the covariance.
inline constexpr int kGyroBias = 0, kGyroScale = 3, kGyroMisalignment = 6;
/// The parameter index of the misalignment M(row, col), row ≠ col (the order above).
constexpr int gyro_misalignment_index(int row, int col) {
  return kGyroMisalignment + 2 * row + (col > row ? col - 1 : col);
}
const char* gyro_parameter_name(int i);

struct GyroRun {
  std::string name;
  rotation_table::TableRun plan;  // mounting as planned
  rotation_table::RunSegmentation segmentation;
};

struct GyroTableOptions {
  Geodetic site;
  double sensitivity = 1.0;  // nominal counts per rad/s (1 for SI logs)
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();
  bool estimate_azimuth = true;  // false: the plan's zero azimuth is known
  bool robust = false;           // Huber loss on the window residuals
  /// When given, static windows' accelerometer means (log units) refine each run's mounting so
  /// that the table axis is where these calibrated accelerometers see it.
  std::optional<TriadModel> accel;
  /// 1σ of the direction those accelerometers give (their calibration's misalignment, bias/g and
  /// scale-factor σ): M is only as well known as the frame it is expressed in, so this enters the
  /// misalignment σ in quadrature.
  double accel_axis_sigma_rad = 0.0;
};

struct GyroWindowFit {
  int run = 0, segment = 0;
  rotation_table::TableSegment::Kind kind = rotation_table::TableSegment::Kind::kStatic;
  double rate_rad_s = 0.0, angle_rad = 0.0, duration_s = 0.0;
  Eigen::Vector3d residual_rad_s = Eigen::Vector3d::Zero();  // ū − model, divided by N
  Eigen::Vector3d before_rad_s = Eigen::Vector3d::Zero();    // with the nominal model (bias at rest removed)
  Eigen::Vector3d sigma_rad_s = Eigen::Vector3d::Zero();
};

struct GyroCalibration {
  TriadModel model;
  Eigen::Matrix<double, kGyroParams, kGyroParams> covariance = Eigen::Matrix<double, kGyroParams, kGyroParams>::Zero();
  Eigen::Matrix<double, kGyroParams, 1> sigma = Eigen::Matrix<double, kGyroParams, 1>::Zero();
  double azimuth_rad = 0.0, azimuth_sigma_rad = 0.0;  // table zero mark from north (fitted or as planned)
  bool azimuth_estimated = false;
  /// False where the horizontal Earth rate is too small to fix the azimuth (near a pole): it is
  /// then held at the plan's value, its σ is NaN, and `azimuth_note` says why.
  bool azimuth_observable = true;
  std::string azimuth_note;
  std::vector<GyroWindowFit> windows;
  std::vector<Eigen::Vector3d> table_axis_b;  // per run, the table axis as used
  double residual_rms_rad_s = 0.0, residual_rms_before_rad_s = 0.0, reduced_chi2 = 0.0, condition_number = 0.0;
  /// IEEE Std 952-style, per axis, from the rate plateaus about it; NaN when the plan lacks them:
  /// nonlinearity = max over plateaus of |residual along the axis| / |rate|, asymmetry = mean
  /// scale-factor error of the + plateaus minus that of the − plateaus (both ppm).
  Eigen::Vector3d sf_nonlinearity_ppm = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d sf_asymmetry_ppm = Eigen::Vector3d::Constant(NAN);
  std::string solver;
  SolveStatus status;
};

GyroCalibration calibrate_gyro_table(const std::vector<GyroRun>& runs, const GyroTableOptions& options);

}  // namespace inswb::calib
