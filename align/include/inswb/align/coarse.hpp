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
#include <inswb/devices/imu_log.hpp>
#include <vector>

namespace inswb::align {

struct CoarseSolution {
  Eigen::Matrix3d C_b_n = Eigen::Matrix3d::Identity();
  EulerZyx euler_nb;
  /// |d_b × ω| / |ω|: the sine of the angle between gravity and the measured rate. Near 0 (at
  /// the poles, or a gyro that does not see Earth rate) the heading is undefined.
  double heading_leverage = 0.0;
};

/// Coarse alignment from mean specific force [m/s²] and mean angular rate [rad/s], body frame.
/// `down_n` is the plumb line in n: normal gravity above the ellipsoid leans north–south off the
/// ellipsoid normal (1e-8 rad at 50 m, 60°), and that lean is the levelling's reference
/// (it has no east component; n_n = e_n × down_n, e_n = east).
/// Throws std::invalid_argument when f is zero or f and ω are parallel.
CoarseSolution coarse_align(const Eigen::Vector3d& f_ib_b, const Eigen::Vector3d& omega_ib_b,
                            const Eigen::Vector3d& down_n = Eigen::Vector3d::UnitZ());

/// The running coarse estimate (DESIGN "alignment.json"): the solution from the cumulative means
/// since the start of the log, evaluated at `output_rate_hz`; the paper's automatic stop ends the
/// coarse stage when the standard deviation of those yaw values over the last `window_s` falls
/// below `threshold_rad` (paper §2.4, Fig. 11), or after `fixed_duration_s` when that is set.
struct CoarseOptions {
  double output_rate_hz = 10.0;
  double window_s = 10.0;
  double threshold_rad = 0.0017453292519943296;       // 0.1°
  double fixed_duration_s = 0.0;                      // > 0: stop there, no rule
  Eigen::Vector3d down_n = Eigen::Vector3d::UnitZ();  // g_n / |g_n| of the site
};

struct CoarseSample {
  double t_s = 0.0;  // seconds from the first sample
  EulerZyx euler_nb;
  double yaw_window_std_rad = -1.0;  // −1 until a full window exists
};

struct CoarseRun {
  std::vector<CoarseSample> history;  // the paper's Figs. 11 and 14–16
  CoarseSolution solution;            // at the stop
  double stop_time_s = 0.0;
  bool stopped_by_rule = false;  // false: the log ended (or fixed duration) before the rule fired
};

/// Needs rates (increments are divided by their interval) of both triads; throws
/// std::invalid_argument for a log without them or shorter than one output interval.
CoarseRun run_coarse(const ImuLog& log, const CoarseOptions& options = {});

}  // namespace inswb::align
