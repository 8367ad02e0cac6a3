#pragma once
// Coarse alignment on a disturbed (swaying) base in inertial frames (the "i0" method; Qin Yongyuan,
// Yan Gongmin et al.; Groves 2013 §14.2.1 for the principle). Sway and vibration rotate and shake
// the body, but the velocity they give averages to nothing, while gravity, seen from inertial space,
// turns with the Earth. So, with b0 and n0 the body and navigation frames frozen at the start:
//   C_b_ib0(t):  the body attitude integrated from the gyros (increments, quaternion update);
//   V_b0(t)   = ∫ C_b_ib0 f_ib_b dt                 (measured, sway averages out);
//   V_n0(t)   = ∫ C_n_in0(τ) (0, 0, −g) dτ           (known: the Earth turns the plumb line);
//   V_n0(t)   = C_b0_n0 V_b0(t) for all t           → Wahba's problem, solved by SVD;
//   C_b_n(T)  = C_n_in0(T)ᵀ C_b0_n0 C_b_ib0(T).
#include <Eigen/Core>
#include <inswb/align/coarse.hpp>
#include <inswb/devices/imu_log.hpp>
#include <inswb/devices/site.hpp>

namespace inswb::align {

struct InertialCoarseOptions {
  double vector_interval_s = 1.0;  // V_b0 and V_n0 are compared every this many seconds
};

struct InertialCoarseSolution {
  Eigen::Matrix3d C_b_n = Eigen::Matrix3d::Identity();  // at the end of the log
  EulerZyx euler_nb;
  double fit_residual = 0.0;  // rms misfit of the unit vectors after the rotation (rad-like)
};

/// Needs both triads as rates or increments; throws std::invalid_argument for less than 10 s.
InertialCoarseSolution inertial_coarse_align(const ImuLog& log, const SiteReference& site,
                                             const InertialCoarseOptions& options = {});
/// The same over the first n samples of the log (read where they are, not copied).
InertialCoarseSolution inertial_coarse_align(const ImuLog& log, std::size_t n, const SiteReference& site,
                                             const InertialCoarseOptions& options = {});

}  // namespace inswb::align
