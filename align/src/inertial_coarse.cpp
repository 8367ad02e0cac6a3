#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <inswb/align/inertial_coarse.hpp>
#include <inswb/devices/error.hpp>
#include <stdexcept>
#include <vector>

namespace inswb::align {
namespace {

// C_n_in0(t): the navigation frame at t seen from the inertial frame n0 frozen at the start; the
// Earth (and n with it) turns by Ω t about the polar axis, (cos L, 0, −sin L) in NED.
Eigen::Matrix3d C_n_in0(double t, double lat, double omega) {
  const Eigen::Vector3d axis(std::cos(lat), 0.0, -std::sin(lat));
  return Eigen::AngleAxisd(omega * t, axis).toRotationMatrix();
}

// ∫_0^t C_n_in0(τ) f dτ in closed form (Rodrigues: ∫ R(Ωτ) = t·aaᵀ + sin(Ωt)/Ω [I − aaᵀ] + (1 − cos Ωt)/Ω [a×]).
Eigen::Vector3d gravity_integral(double t, double lat, double omega, const Eigen::Vector3d& f_n) {
  const Eigen::Vector3d a(std::cos(lat), 0.0, -std::sin(lat));
  const Eigen::Matrix3d aa = a * a.transpose();
  const Eigen::Matrix3d K = skew(a);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double wt = omega * t;
  return (t * aa + std::sin(wt) / omega * (I - aa) + (1.0 - std::cos(wt)) / omega * K) * f_n;
}

}  // namespace

InertialCoarseSolution inertial_coarse_align(const ImuLog& in, const SiteReference& site,
                                             const InertialCoarseOptions& o) {
  return inertial_coarse_align(in, in.size(), site, o);
}

InertialCoarseSolution inertial_coarse_align(const ImuLog& in, std::size_t n, const SiteReference& site,
                                             const InertialCoarseOptions& o) {
  n = std::min(n, in.size());
  if (!in.has_gyro() || !in.has_accel()) throw std::invalid_argument("inertial_coarse_align: needs both triads");
  if (in.gyro_signal == Signal::kCounts || in.accel_signal == Signal::kCounts)
    throw std::invalid_argument("inertial_coarse_align: calibrate raw counts first");
  const double T = n == 0 ? 0.0 : static_cast<double>(in.t_ns[n - 1] - in.t_ns.front()) * 1e-9;
  if (T < 10.0) throw InsufficientDataError("the inertial-frame coarse alignment needs at least 10 s");
  const double dt0 = median_dt_s(in.t_ns.data(), n);
  const SiteReference& ref = site;
  const double omega = earth_rate_rad_s();
  const Eigen::Vector3d f_n(0.0, 0.0, -ref.g_mps2);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // C_b_ib0
  Eigen::Vector3d v_b0 = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> vb, vn;
  double next = o.vector_interval_s;
  for (std::size_t k = 0; k < n; ++k) {
    const double dt = k == 0 ? dt0 : static_cast<double>(in.t_ns[k] - in.t_ns[k - 1]) * 1e-9;
    const ImuSample s = in.sample(k);
    const Eigen::Vector3d dtheta = in.gyro_signal == Signal::kIncrement ? s.gyro : Eigen::Vector3d(s.gyro * dt);
    const Eigen::Vector3d dv = in.accel_signal == Signal::kIncrement ? s.accel : Eigen::Vector3d(s.accel * dt);
    // Velocity increment resolved at the mid-interval attitude, then the attitude update.
    const double angle = dtheta.norm();
    const Eigen::Quaterniond dq_half =
        angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * angle, dtheta / angle)) : Eigen::Quaterniond::Identity();
    v_b0 += (q * dq_half) * dv;
    q = (angle > 0 ? q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta / angle)) : q).normalized();
    const double t = static_cast<double>(in.t_ns[k] - in.t_ns.front()) * 1e-9 + dt0;  // time since the log began
    if (t + 1e-9 >= next) {
      vb.push_back(v_b0);
      vn.push_back(gravity_integral(t, site.position.lat_rad, omega, f_n));
      next += o.vector_interval_s;
    }
  }
  // Wahba: maximize Σ w_j v_n0,jᵀ C v_b0,j with unit vectors (their directions carry the
  // information; later vectors, longer and less disturbed, get the larger weights |v|).
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < vb.size(); ++j) B += vn[j].norm() * vn[j].normalized() * vb[j].normalized().transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d C_b0_n0 = svd.matrixU() * D * svd.matrixV().transpose();
  InertialCoarseSolution out;
  out.C_b_n = C_n_in0(T + dt0, site.position.lat_rad, omega).transpose() * C_b0_n0 * q.toRotationMatrix();
  out.euler_nb = euler_from_C_b_n(out.C_b_n);
  double r2 = 0.0;
  for (std::size_t j = 0; j < vb.size(); ++j) r2 += (vn[j].normalized() - C_b0_n0 * vb[j].normalized()).squaredNorm();
  out.fit_residual = std::sqrt(r2 / static_cast<double>(vb.size()));
  return out;
}

}  // namespace inswb::align
