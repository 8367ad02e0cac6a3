#pragma once
// Analytic (double-vector) coarse alignment on a static base, derived afresh in SI for our
// conventions (docs/alignment.md; the paper's eqs. 1–4 with their typos corrected).
//
// At rest f_ib_b = C_n_b (0, 0, −g) and ω_ib_b = C_n_b Ω (cos L, 0, −sin L). In NED the down axis
// is −f/|f|, east is down × ω_ie (Ω cos L along +east, whatever the hemisphere), north is
// east × down. Resolving the three in b gives the rows of C_b_n:
//   d_b = −f/|f|,  e_b = (d_b × ω)/|d_b × ω|,  n_b = e_b × d_b,  C_b_n = [n_b e_b d_b]ᵀ.
// Roll and pitch come from f alone, so gyro noise cannot leak into the levelling; the gyros set
// the heading only. The result is orthonormal by construction.
#include <Eigen/Core>

#include <inswb/devices/frames.hpp>

namespace inswb::align {

struct CoarseSolution {
  Eigen::Matrix3d C_b_n = Eigen::Matrix3d::Identity();
  EulerZyx euler_nb;
  /// |d_b × ω| / |ω|: the sine of the angle between gravity and the measured rate. Near 0 (at
  /// the poles, or a gyro that does not see Earth rate) the heading is undefined.
  double heading_leverage = 0.0;
};

/// Coarse alignment from mean specific force [m/s²] and mean angular rate [rad/s], body frame.
/// Throws std::invalid_argument when f is zero or f and ω are parallel.
CoarseSolution coarse_align(const Eigen::Vector3d& f_ib_b, const Eigen::Vector3d& omega_ib_b);

}  // namespace inswb::align
