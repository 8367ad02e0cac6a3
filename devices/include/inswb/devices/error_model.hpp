#pragma once
// The sensor error model of one triad (docs/conventions.md, "Sensor error model"):
//   u = N (I + S)(I + M) x + b + w
// x the true quantity in SI, u the output (SI, or counts when N ≠ 1), S = diag(scale factors),
// M misalignment / non-orthogonality with zero diagonal (row i: the small-angle direction of
// sensor i's input axis in b), b bias in output units, N the nominal sensitivity (counts per SI
// unit; 1 for SI output). The correction is x = K (u − b), K = (N (I + S)(I + M))⁻¹.
// For the accelerometer, the body frame is defined by the triad: M is lower triangular.
#include <Eigen/Core>

namespace inswb {

struct TriadModel {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();          // output units
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Zero();  // S diagonal, dimensionless
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Zero();  // M [rad], zero diagonal
  double sensitivity = 1.0;                                // N, counts per SI unit

  /// N (I + S)(I + M).
  Eigen::Matrix3d forward_matrix() const;
  /// K = (N (I + S)(I + M))⁻¹.
  Eigen::Matrix3d correction_matrix() const;
};

/// Noise-free forward model: u = N (I + S)(I + M) x + b.
Eigen::Vector3d apply(const TriadModel& model, const Eigen::Vector3d& x);
/// The correction: x = K (u − b).
Eigen::Vector3d correct(const TriadModel& model, const Eigen::Vector3d& u);
/// The forward model for an integrated quantity over dt seconds: N (I + S)(I + M) Δx + b·dt.
Eigen::Vector3d apply_increment(const TriadModel& model, const Eigen::Vector3d& dx, double dt_s);

/// Both triads: what the calibration files carry (gyro and accelerometer).
struct ImuCalibration {
  TriadModel gyro;
  TriadModel accel;
};

}  // namespace inswb
