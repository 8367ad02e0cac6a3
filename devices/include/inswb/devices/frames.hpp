#pragma once
// Frames and attitude (docs/conventions.md): n = local-level NED, b = body FRD.
// C_b_n takes body vectors to n: v_n = C_b_n * v_b. Euler angles are aerospace ZYX:
// C_b_n = Rz(yaw) * Ry(pitch) * Rx(roll), yaw from north, positive towards east.
#include <Eigen/Core>

namespace inswb {

struct EulerZyx {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

/// C_b_n = Rz(yaw) Ry(pitch) Rx(roll) (Groves 2013, eq. 2.22 transposed to C_b_n).
Eigen::Matrix3d C_b_n_from_euler(const EulerZyx& euler_nb);
/// Inverse of C_b_n_from_euler; yaw in (-π, π]. At pitch ±90° roll is set to 0.
EulerZyx euler_from_C_b_n(const Eigen::Matrix3d& C_b_n);
/// Rotation by `angle_rad` about the unit vector `axis` (right hand), exact Rodrigues formula
/// evaluated with the portable sine/cosine of det_math.hpp so that results are bit-reproducible.
Eigen::Matrix3d rotation_about(const Eigen::Vector3d& axis, double angle_rad);
/// The rotation of rotation vector φ (angle |φ|, axis φ/|φ|): exp([φ×]) by Rodrigues' formula,
/// with sin(a)/a and (1 − cos a)/a² from their series below a = 0.01 (exact to rounding there,
/// and no square root, division or sine for the microradian steps of a strapdown update).
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& phi_rad);
/// [v×]: skew(v) * w == v.cross(w).
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
/// Wraps an angle to (-π, π].
double wrap_pi(double angle_rad);
/// Wraps an angle to [0, 2π).
double wrap_two_pi(double angle_rad);
/// True when `C` is a proper signed permutation (every row and column one ±1, det +1).
bool is_signed_permutation(const Eigen::Matrix3d& C);

}  // namespace inswb
