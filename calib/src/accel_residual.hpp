#pragma once
// Static-pose accelerometer residual (docs/calibration.md, eq. A1):
//   r = (|K (u − b)| − g) / σ,   K = (N (I + S)(I + M))⁻¹,
// M unit lower triangular: (I + M)⁻¹ = [[1,0,0], [−m10,1,0], [m10·m21 − m20, −m21, 1]].
// Parameters p: b_x b_y b_z, s_x s_y s_z, m10 m20 m21.
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <cmath>

namespace inswb::calib::detail {

struct AccelPoseResidual {
  AccelPoseResidual(const Eigen::Vector3d& u, double g, double inv_sigma, double inv_sensitivity)
      : u(u), g(g), inv_sigma(inv_sigma), inv_n(inv_sensitivity) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    const T v0 = (T(u[0]) - p[0]) * T(inv_n) / (T(1.0) + p[3]);
    const T v1 = (T(u[1]) - p[1]) * T(inv_n) / (T(1.0) + p[4]);
    const T v2 = (T(u[2]) - p[2]) * T(inv_n) / (T(1.0) + p[5]);
    const T x0 = v0;
    const T x1 = -p[6] * v0 + v1;
    const T x2 = (p[6] * p[8] - p[7]) * v0 - p[8] * v1 + v2;
    r[0] = (sqrt(x0 * x0 + x1 * x1 + x2 * x2) - T(g)) * T(inv_sigma);
    return true;
  }
  Eigen::Vector3d u;
  double g, inv_sigma, inv_n;
};

// Known orientation (eq. A2): r = (K (u − b) − g R(δ) up) / σ, three components; p as above, then
// δ (angle-axis, rad).
struct AccelPlannedResidual {
  AccelPlannedResidual(const Eigen::Vector3d& u, const Eigen::Vector3d& up, double g, double inv_sigma,
                       double inv_sensitivity)
      : u(u), up(up), g(g), inv_sigma(inv_sigma), inv_n(inv_sensitivity) {}
  template <typename T>
  bool operator()(const T* p, const T* delta, T* r) const {
    const T v0 = (T(u[0]) - p[0]) * T(inv_n) / (T(1.0) + p[3]);
    const T v1 = (T(u[1]) - p[1]) * T(inv_n) / (T(1.0) + p[4]);
    const T v2 = (T(u[2]) - p[2]) * T(inv_n) / (T(1.0) + p[5]);
    const T x[3] = {v0, -p[6] * v0 + v1, (p[6] * p[8] - p[7]) * v0 - p[8] * v1 + v2};
    const T up_t[3] = {T(up[0] * g), T(up[1] * g), T(up[2] * g)};
    T expected[3];
    ceres::AngleAxisRotatePoint(delta, up_t, expected);
    for (int i = 0; i < 3; ++i) r[i] = (x[i] - expected[i]) * T(inv_sigma);
    return true;
  }
  Eigen::Vector3d u, up;
  double g, inv_sigma, inv_n;
};

}  // namespace inswb::calib::detail
