#include <Eigen/LU>
#include <cmath>
#include <inswb/devices/det_math.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {

Eigen::Matrix3d C_b_n_from_euler(const EulerZyx& e) {
  const double cr = std::cos(e.roll_rad), sr = std::sin(e.roll_rad);
  const double cp = std::cos(e.pitch_rad), sp = std::sin(e.pitch_rad);
  const double cy = std::cos(e.yaw_rad), sy = std::sin(e.yaw_rad);
  Eigen::Matrix3d C;  // Rz(yaw) Ry(pitch) Rx(roll), Groves (2013) eq. 2.22 transposed
  C << cp * cy, -cr * sy + sr * sp * cy, sr * sy + cr * sp * cy, cp * sy, cr * cy + sr * sp * sy,
      -sr * cy + cr * sp * sy, -sp, sr * cp, cr * cp;
  return C;
}

EulerZyx euler_from_C_b_n(const Eigen::Matrix3d& C) {
  EulerZyx e;  // Groves (2013) eq. 2.23
  const double s = std::max(-1.0, std::min(1.0, -C(2, 0)));
  e.pitch_rad = std::asin(s);
  if (std::abs(s) > 1.0 - 1e-12) {  // gimbal lock: put the whole rotation into yaw
    e.roll_rad = 0.0;
    e.yaw_rad = std::atan2(-C(0, 1), C(1, 1));
  } else {
    e.roll_rad = std::atan2(C(2, 1), C(2, 2));
    e.yaw_rad = std::atan2(C(1, 0), C(0, 0));
  }
  e.yaw_rad = wrap_pi(e.yaw_rad);
  return e;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Matrix3d rotation_about(const Eigen::Vector3d& axis, double angle_rad) {
  double s = 0.0, c = 0.0;
  det::sincos(angle_rad, &s, &c);
  const Eigen::Matrix3d K = skew(axis);
  return Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * K * K;  // Rodrigues
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& phi_rad) {
  const double a2 = phi_rad.squaredNorm();
  double s = 1.0, c = 0.5;  // sin(a)/a and (1 − cos a)/a²
  if (a2 < 1e-4) {          // Taylor to a⁶: the first term left out is below a⁸/9! < 3e-22
    s = 1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0));
    c = 0.5 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0)));
  } else {
    const double a = std::sqrt(a2);
    const double h = std::sin(0.5 * a) / a;
    s = std::sin(a) / a;
    c = 2.0 * h * h;  // 1 − cos a = 2 sin²(a/2), without the cancellation
  }
  // Rodrigues: exp([φ×]) = I + s [φ×] + c [φ×]², with [φ×]² = φφᵀ − a² I written out.
  const double x = phi_rad.x(), y = phi_rad.y(), z = phi_rad.z();
  Eigen::Matrix3d C;
  C << 1.0 - c * (y * y + z * z), c * x * y - s * z, c * x * z + s * y, c * x * y + s * z, 1.0 - c * (x * x + z * z),
      c * y * z - s * x, c * x * z - s * y, c * y * z + s * x, 1.0 - c * (x * x + y * y);
  return C;
}

double wrap_pi(double a) {
  double w = std::remainder(a, 2.0 * units::kPi);  // in [−π, π]
  if (w <= -units::kPi) w += 2.0 * units::kPi;
  return w;
}

double wrap_two_pi(double a) {
  double w = std::fmod(a, 2.0 * units::kPi);
  if (w < 0.0) w += 2.0 * units::kPi;
  if (w >= 2.0 * units::kPi) w = 0.0;
  return w;
}

bool is_signed_permutation(const Eigen::Matrix3d& C) {
  for (int i = 0; i < 3; ++i) {
    int row_nonzero = 0, col_nonzero = 0;
    for (int j = 0; j < 3; ++j) {
      for (double v : {C(i, j), C(j, i)}) {
        if (v != 0.0 && std::abs(v) != 1.0) return false;
      }
      row_nonzero += C(i, j) != 0.0;
      col_nonzero += C(j, i) != 0.0;
    }
    if (row_nonzero != 1 || col_nonzero != 1) return false;
  }
  return C.determinant() > 0.0;
}

}  // namespace inswb
