#pragma once
// `inswb export`: the noise figures of noise.json and the correction matrices of the calibration
// files, written in the file and keys another tool reads (docs/exports.md): OpenVINS
// kalibr_imu_chain.yaml, VINS-Mono/Fusion, ORB-SLAM3, KF-GINS and Kalibr's imu.yaml.
#include <Eigen/Core>
#include <filesystem>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/calibration.hpp>
#include <optional>
#include <string>

namespace inswb::app {

enum class ExportFormat { kOpenVins, kVins, kOrbSlam3, kKfGins, kKalibr };
/// "openvins", "vins", "orbslam3", "kfgins", "kalibr"; InputError listing the names for another.
ExportFormat parse_export_format(const std::string& name);
const char* export_format_name(ExportFormat format);

struct ExportOptions {
  ExportFormat format = ExportFormat::kKalibr;
  double inflate = 1.0;  // multiplies the noise figures (≥ 1, finite); recorded in the file
};

/// Reads DIR's noise.json (required) and accel/gyro_calibration.json (when present), writes OUT
/// atomically (temporary name, renamed into place; nothing left on failure); returns what it wrote.
/// InputError (file and reason) for a missing or malformed input, an inflate < 1, an OUT that is a
/// folder, an input, or cannot be written.
std::filesystem::path export_results(const std::filesystem::path& dir, const ExportOptions& options,
                                     const std::filesystem::path& out);

// The pieces, for the formats and their tests.

/// noise.json read into the part of an Allan result imu.yaml is written from: the sample rate and,
/// per axis, the white, bias-instability and random-walk terms (SI, value / lo / hi /
/// identifiable). InputError naming the file and the key for a noise.json of another shape.
calib::AllanResult read_noise_terms(const std::filesystem::path& noise_json);
/// Every term's value and bounds multiplied by `factor` (the --inflate of the export).
calib::AllanResult scaled_noise_terms(calib::AllanResult terms, double factor);

/// Per triad, the figures a filter takes: calib::filter_noise (the largest over the triad's axes,
/// an unresolved term through its upper bound, as imu.yaml) and the bias instability alike.
struct TriadExportNoise {
  bool present = false;
  double white = 0.0;             // N [rad/s/√Hz | m/s²/√Hz], continuous time
  double random_walk = 0.0;       // K [rad/s²/√Hz | m/s³/√Hz]
  double bias_instability = 0.0;  // B [rad/s | m/s²], the flicker floor being 0.664 B
  bool white_bounded = false, random_walk_bounded = false, bias_instability_bounded = false;
};
struct ExportNoise {
  double sample_rate_hz = 0.0;  // the log's rate
  TriadExportNoise gyro, accel;
};
ExportNoise export_noise(const calib::AllanResult& terms);

/// OpenVINS's intrinsics of one triad (docs "IMU Intrinsic Models"): true = R_sensor_to_imu · D ·
/// (measured − bias), D lower triangular with a positive diagonal (its KALIBR model), written as
/// T = D⁻¹ and R_imu_to_sensor = R_sensor_to_imuᵀ. From inswb's x = K (u − b): K = R · D exactly
/// (a QL factorization); for the accelerometer, whose K is lower triangular, R = I.
struct OpenVinsTriad {
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_imu_to_sensor = Eigen::Matrix3d::Identity();
};
/// InputError naming `source` when K is not invertible with a positive determinant.
OpenVinsTriad openvins_triad(const Eigen::Matrix3d& K, const std::string& source);

/// A first-order Gauss–Markov bias (KF-GINS: steady-state σ, correlation time T, driving noise
/// 2σ²/T) matched to the Allan terms: its Allan deviation peaks at 0.6174 σ (τ = 1.893 T, IEEE
/// 952-1997 Annex C's exponentially correlated noise), set equal to the flicker floor 0.6643 B,
/// and its short-τ random walk √(2σ²/T) equal to K.
struct GaussMarkov {
  double sigma = 0.0;  // [rad/s | m/s²]
  double corr_time_s = 0.0;
};
inline constexpr double kGaussMarkovPeakPerSigma = 0.6173642831;  // max over x of √((2x−3+4e^−x−e^−2x)/x²)
inline constexpr double kFlickerFloorPerB = 0.6642824703;         // √(2 ln 2 / π)
GaussMarkov gauss_markov(double bias_instability, double random_walk);

/// What an export reads besides noise.json: the calibration files of DIR that exist.
struct ExportCalibrations {
  std::optional<TriadCalibration> accel, gyro;
  std::optional<double> accel_g_mps2;  // the gravity the accelerometer calibration used
};
ExportCalibrations read_export_calibrations(const std::filesystem::path& dir);

}  // namespace inswb::app
