#pragma once
// Rotations in place (the IMU at the centre of rotation, position fixed): holds, rotations by a
// given angle, and constant-rate spins about axes fixed in n, each with trapezoidal rate ramps.
// During a segment C_b_n(τ) = R(a_n, θ(τ)) C_b_n(start), so ω_nb_b = θ̇ C_b_n(start)ᵀ a_n has a
// constant direction (R leaves its own axis unchanged).
#include <Eigen/Core>
#include <vector>

namespace inswb {

struct MotionSegment {
  enum class Kind { kHold, kRotate, kSpin };
  Kind kind = Kind::kHold;
  double duration_s = 0.0;  // hold: its length; spin: the constant-rate part (ramps add to it)
  Eigen::Vector3d axis_n = Eigen::Vector3d::UnitZ();  // unit axis in n (rotate, spin)
  double angle_rad = 0.0;                             // rotate: signed angle about axis_n
  double rate_rad_s = 0.0;                            // rotate: peak |rate|; spin: signed constant rate
  double accel_rad_s2 = 0.0;                          // ramp acceleration magnitude; 0 means an instant change of rate
};

struct Motion {
  Eigen::Matrix3d C_b_n0 = Eigen::Matrix3d::Identity();  // attitude at the start
  std::vector<MotionSegment> segments;
};

/// A multi-position session: a hold at each attitude, consecutive attitudes joined by the single
/// rotation about an n-fixed axis that takes one to the next (C_next = R C_prev), at `rate_rad_s`
/// with ramps of `accel_rad_s2`. Throws std::invalid_argument for mismatched sizes.
Motion multi_position(const std::vector<Eigen::Matrix3d>& C_b_n, const std::vector<double>& hold_s, double rate_rad_s,
                      double accel_rad_s2);

/// A Motion with each segment's timing and start attitude resolved.
class Trajectory {
 public:
  /// Throws std::invalid_argument for a non-unit axis, non-positive rates or durations.
  explicit Trajectory(const Motion& motion);

  double duration_s() const { return pieces_.empty() ? 0.0 : pieces_.back().t_end; }
  /// C_b_n at time τ (seconds from the start); before 0 and after the end the attitude holds.
  Eigen::Matrix3d C_b_n(double t_s) const;
  /// ω_nb_b at τ [rad/s].
  Eigen::Vector3d omega_nb_b(double t_s) const;
  /// ∫ ω_nb_b dτ over [a, b] (exact) and ∫ C_n_b dτ over [a, b] (3-point Gauss–Legendre per
  /// piece, exact for holds).
  void integrate(double a_s, double b_s, Eigen::Vector3d* dtheta_nb_b, Eigen::Matrix3d* int_C_n_b) const;

  struct Piece {
    MotionSegment segment;
    double t_begin = 0.0, t_end = 0.0;   // [s]
    double t_ramp = 0.0, t_const = 0.0;  // ramp and constant-rate durations
    double peak_rate = 0.0;              // |θ̇| at the plateau
    double total_angle = 0.0;            // |θ| at the end
    double sign = 1.0;
    Eigen::Matrix3d C_b_n_begin = Eigen::Matrix3d::Identity();
    Eigen::Vector3d axis_b = Eigen::Vector3d::Zero();  // C_b_n_beginᵀ a_n
  };
  const std::vector<Piece>& pieces() const { return pieces_; }

 private:
  std::size_t piece_at(double t_s) const;
  static double angle(const Piece& p, double tau);
  static double rate(const Piece& p, double tau);

  std::vector<Piece> pieces_;
  Eigen::Matrix3d C_b_n_end_ = Eigen::Matrix3d::Identity();
};

}  // namespace inswb
