#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/motion.hpp>
#include <stdexcept>

namespace inswb {
namespace {

void resolve_timing(Trajectory::Piece& p) {
  const MotionSegment& s = p.segment;
  const double a = s.accel_rad_s2;
  switch (s.kind) {
    case MotionSegment::Kind::kHold:
      if (!(s.duration_s > 0.0)) throw std::invalid_argument("motion: a hold needs a positive duration");
      p.t_const = s.duration_s;
      return;
    case MotionSegment::Kind::kRotate: {
      const double A = std::abs(s.angle_rad), w = s.rate_rad_s;
      if (!(w > 0.0) || !(A > 0.0)) throw std::invalid_argument("motion: a rotation needs a positive rate and angle");
      p.sign = s.angle_rad < 0.0 ? -1.0 : 1.0;
      p.total_angle = A;
      if (a > 0.0 && A < w * w / a) {  // triangular rate profile: the plateau is never reached
        p.t_ramp = std::sqrt(A / a);
        p.peak_rate = a * p.t_ramp;
      } else {
        p.t_ramp = a > 0.0 ? w / a : 0.0;
        p.peak_rate = w;
        p.t_const = (A - w * p.t_ramp) / w;
      }
      return;
    }
    case MotionSegment::Kind::kSpin: {
      const double w = std::abs(s.rate_rad_s);
      if (!(w > 0.0) || !(s.duration_s >= 0.0))
        throw std::invalid_argument("motion: a spin needs a rate and a duration");
      p.sign = s.rate_rad_s < 0.0 ? -1.0 : 1.0;
      p.peak_rate = w;
      p.t_ramp = a > 0.0 ? w / a : 0.0;
      p.t_const = s.duration_s;
      p.total_angle = w * (p.t_ramp + p.t_const);
      return;
    }
  }
}

}  // namespace

Motion multi_position(const std::vector<Eigen::Matrix3d>& C_b_n, const std::vector<double>& hold_s, double rate,
                      double accel) {
  if (C_b_n.empty() || C_b_n.size() != hold_s.size())
    throw std::invalid_argument("multi_position: one hold per attitude");
  Motion m;
  m.C_b_n0 = C_b_n.front();
  for (std::size_t i = 0; i < C_b_n.size(); ++i) {
    if (i > 0) {
      const Eigen::AngleAxisd aa(Eigen::Matrix3d(C_b_n[i] * C_b_n[i - 1].transpose()));
      if (aa.angle() > 1e-9) {
        MotionSegment rot;
        rot.kind = MotionSegment::Kind::kRotate;
        rot.axis_n = aa.axis().normalized();
        rot.angle_rad = aa.angle();
        rot.rate_rad_s = rate;
        rot.accel_rad_s2 = accel;
        m.segments.push_back(rot);
      }
    }
    MotionSegment hold;
    hold.duration_s = hold_s[i];
    m.segments.push_back(hold);
  }
  return m;
}

Trajectory::Trajectory(const Motion& motion) {
  Eigen::Matrix3d C = motion.C_b_n0;
  double t = 0.0;
  for (const auto& seg : motion.segments) {
    if (seg.kind != MotionSegment::Kind::kHold && std::abs(seg.axis_n.norm() - 1.0) > 1e-12)
      throw std::invalid_argument("motion: rotation axes must be unit vectors");
    Piece p;
    p.segment = seg;
    resolve_timing(p);
    p.t_begin = t;
    p.t_end = t + 2.0 * p.t_ramp + p.t_const;
    p.C_b_n_begin = C;
    p.axis_b = C.transpose() * seg.axis_n;
    if (seg.kind != MotionSegment::Kind::kHold) C = rotation_about(seg.axis_n, p.sign * p.total_angle) * C;
    t = p.t_end;
    pieces_.push_back(p);
  }
  C_b_n_end_ = C;
}

double Trajectory::angle(const Piece& p, double tau) {
  if (p.segment.kind == MotionSegment::Kind::kHold) return 0.0;
  const double a = p.t_ramp > 0.0 ? p.peak_rate / p.t_ramp : 0.0;
  const double T = 2.0 * p.t_ramp + p.t_const;
  tau = std::clamp(tau, 0.0, T);
  if (tau < p.t_ramp) return p.sign * 0.5 * a * tau * tau;
  if (tau <= p.t_ramp + p.t_const) return p.sign * (0.5 * a * p.t_ramp * p.t_ramp + p.peak_rate * (tau - p.t_ramp));
  const double rest = T - tau;
  return p.sign * (p.total_angle - 0.5 * a * rest * rest);
}

double Trajectory::rate(const Piece& p, double tau) {
  if (p.segment.kind == MotionSegment::Kind::kHold) return 0.0;
  const double T = 2.0 * p.t_ramp + p.t_const;
  if (tau < 0.0 || tau > T) return 0.0;
  if (tau < p.t_ramp) return p.sign * p.peak_rate * tau / p.t_ramp;
  if (tau <= p.t_ramp + p.t_const) return p.sign * p.peak_rate;
  return p.sign * p.peak_rate * (T - tau) / p.t_ramp;
}

std::size_t Trajectory::piece_at(double t_s) const {
  const auto it =
      std::upper_bound(pieces_.begin(), pieces_.end(), t_s, [](double t, const Piece& p) { return t < p.t_end; });
  return static_cast<std::size_t>(
      std::min<std::ptrdiff_t>(it - pieces_.begin(), static_cast<std::ptrdiff_t>(pieces_.size()) - 1));
}

Eigen::Matrix3d Trajectory::C_b_n(double t_s) const {
  if (pieces_.empty()) return C_b_n_end_;
  if (t_s >= duration_s()) return C_b_n_end_;
  const Piece& p = pieces_[piece_at(std::max(t_s, 0.0))];
  if (p.segment.kind == MotionSegment::Kind::kHold) return p.C_b_n_begin;
  return rotation_about(p.segment.axis_n, angle(p, t_s - p.t_begin)) * p.C_b_n_begin;
}

Eigen::Vector3d Trajectory::omega_nb_b(double t_s) const {
  if (pieces_.empty() || t_s < 0.0 || t_s >= duration_s()) return Eigen::Vector3d::Zero();
  const Piece& p = pieces_[piece_at(t_s)];
  return rate(p, t_s - p.t_begin) * p.axis_b;
}

void Trajectory::integrate(double a_s, double b_s, Eigen::Vector3d* dtheta, Eigen::Matrix3d* int_C) const {
  dtheta->setZero();
  int_C->setZero();
  double t = a_s;
  while (t < b_s) {
    double end = b_s;
    if (!pieces_.empty() && t >= 0.0 && t < duration_s()) {
      const Piece& p = pieces_[piece_at(t)];
      end = std::min(b_s, p.t_end);
      if (p.segment.kind == MotionSegment::Kind::kHold) {
        *int_C += p.C_b_n_begin.transpose() * (end - t);
      } else {
        *dtheta += (angle(p, end - p.t_begin) - angle(p, t - p.t_begin)) * p.axis_b;
        // 3-point Gauss–Legendre on [t, end].
        static constexpr double kNode = 0.77459666924148337704;  // √(3/5)
        const double mid = 0.5 * (t + end), half = 0.5 * (end - t);
        *int_C += half * (5.0 / 9.0) * C_b_n(mid - kNode * half).transpose();
        *int_C += half * (8.0 / 9.0) * C_b_n(mid).transpose();
        *int_C += half * (5.0 / 9.0) * C_b_n(mid + kNode * half).transpose();
      }
    } else {
      if (t < 0.0) end = std::min(b_s, 0.0);
      const Eigen::Matrix3d C = t < 0.0 ? (pieces_.empty() ? C_b_n_end_ : pieces_.front().C_b_n_begin) : C_b_n_end_;
      *int_C += C.transpose() * (end - t);
    }
    t = end;
  }
}

}  // namespace inswb
