#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <inswb/align/fine.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <stdexcept>

namespace inswb::align {
namespace detail {

// The error dynamics move only r, v and φ (rows 0–8 of F; the biases and scale factors are
// random constants between noise kicks), so Φ = [A B; 0 I] and
//   Φ P Φᵀ = [A P11 Aᵀ + A P12 Bᵀ + B P21 Aᵀ + B P22 Bᵀ,  A P12 + B P22;  (A P12 + B P22)ᵀ,  P22]
// for symmetric P: 5.7 k multiply-adds instead of the dense 18.5 k, in a loop that runs once per
// update alone on its core. A Φ of any other shape gets the dense product.
constexpr int kMoving = 9;

double chi2_upper(double k, double z) {
  const double a = 2.0 / (9.0 * k), c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

bool moves_navigation_states_only(const FineMatrix& Phi) {
  constexpr int kFixed = kFineStates - kMoving;
  return Phi.bottomLeftCorner<kFixed, kMoving>().isZero(0.0) && Phi.bottomRightCorner<kFixed, kFixed>().isIdentity(0.0);
}

FineMatrix propagate_covariance(const FineMatrix& Phi, const FineMatrix& P, bool structured) {
  if (!structured) return Phi * P * Phi.transpose();
  constexpr int kFixed = kFineStates - kMoving;
  const Eigen::Matrix<double, kMoving, kMoving> A = Phi.topLeftCorner<kMoving, kMoving>();
  const Eigen::Matrix<double, kMoving, kFixed> B = Phi.topRightCorner<kMoving, kFixed>();
  Eigen::Matrix<double, kMoving, kFineStates> top;  // the first rows of Φ P
  top.noalias() = A.lazyProduct(P.topRows<kMoving>()) + B.lazyProduct(P.bottomRows<kFixed>());
  const Eigen::Matrix<double, kMoving, kMoving> nav =
      top.leftCols<kMoving>().lazyProduct(A.transpose()) + top.rightCols<kFixed>().lazyProduct(B.transpose());
  FineMatrix out;
  out.topLeftCorner<kMoving, kMoving>() = 0.5 * (nav + nav.transpose());  // symmetric to the last bit, as the rest
  out.topRightCorner<kMoving, kFixed>() = top.rightCols<kFixed>();
  out.bottomLeftCorner<kFixed, kMoving>() = top.rightCols<kFixed>().transpose();
  out.bottomRightCorner<kFixed, kFixed>() = P.bottomRightCorner<kFixed, kFixed>();
  return out;
}

}  // namespace detail

namespace {

constexpr int kR = 0, kV = 3, kPhi = 6, kBg = 9, kBa = 12, kSg = 15, kSa = 18;

// Continuous-time error dynamics (fine.hpp) at the block means of corrected f and ω.
FineMatrix dynamics(const Eigen::Matrix3d& C, const Eigen::Vector3d& f_b, const Eigen::Vector3d& w_b,
                    const Eigen::Vector3d& w_ie_n) {
  FineMatrix F = FineMatrix::Zero();
  F.block<3, 3>(kR, kV).setIdentity();
  F.block<3, 3>(kV, kV) = -2.0 * skew(w_ie_n);
  F.block<3, 3>(kV, kPhi) = skew(C * f_b);
  F.block<3, 3>(kV, kBa) = C;
  F.block<3, 3>(kV, kSa) = C * f_b.asDiagonal();
  F.block<3, 3>(kPhi, kPhi) = -skew(w_ie_n);
  F.block<3, 3>(kPhi, kBg) = -C;
  F.block<3, 3>(kPhi, kSg) = -C * w_b.asDiagonal();
  return F;
}

// Continuous process-noise spectral density: white f into δv, white ω into φ, the bias-instability
// Gauss–Markov driving noise into the biases.
FineVector process_psd(const FineModel& m) {
  FineVector q = FineVector::Zero();
  q.segment<3>(kV).setConstant(m.accel.white * m.accel.white);
  q.segment<3>(kPhi).setConstant(m.gyro.white * m.gyro.white);
  q.segment<3>(kBg).setConstant(2.0 * m.gyro.bias_instability * m.gyro.bias_instability / m.gyro.bias_tau_s);
  q.segment<3>(kBa).setConstant(2.0 * m.accel.bias_instability * m.accel.bias_instability / m.accel.bias_tau_s);
  return q;
}

struct Filter {
  Eigen::Matrix3d C;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  Eigen::Vector3d sg = Eigen::Vector3d::Zero(), sa = Eigen::Vector3d::Zero();
  FineMatrix P;

  // Closed loop: the estimated errors go into the navigation solution and the states return to 0.
  void reset(const FineVector& x) {
    r -= x.segment<3>(kR);
    v -= x.segment<3>(kV);
    C = rotation_from_vector(x.segment<3>(kPhi)) * C;  // C = (I + [φ×]) Ĉ
    bg += x.segment<3>(kBg);
    ba += x.segment<3>(kBa);
    sg += x.segment<3>(kSg);
    sa += x.segment<3>(kSa);
  }
};

// Correlated process/measurement noise update (Simon 2006, §7.1): M = E[w_{k−1} v_kᵀ].
template <int Rows>
FineVector correlated_update(FineMatrix& P, const Eigen::Matrix<double, Rows, kFineStates>& H,
                             const Eigen::Matrix<double, Rows, 1>& z, const Eigen::Matrix<double, Rows, Rows>& R,
                             const Eigen::Matrix<double, kFineStates, Rows>& M, double& nis) {
  const Eigen::Matrix<double, kFineStates, Rows> PHt = P * H.transpose() + M;
  const Eigen::Matrix<double, Rows, Rows> HM = H * M;
  const Eigen::Matrix<double, Rows, Rows> S = H * P * H.transpose() + HM + HM.transpose() + R;
  const Eigen::LDLT<Eigen::Matrix<double, Rows, Rows>> ldlt(S);
  const Eigen::Matrix<double, kFineStates, Rows> K = ldlt.solve(PHt.transpose()).transpose();
  nis = z.dot(ldlt.solve(z));  // the innovation is z itself: the closed-loop state is 0 before the update
  P -= K * S * K.transpose();
  P = 0.5 * (P + P.transpose());
  return K * z;
}

}  // namespace

Eigen::Vector3d euler_sigma(const Eigen::Matrix3d& C_b_n, const Eigen::Matrix3d& P_phi) {
  // Jacobian of the Euler angles of (I + [φ×]) Ĉ with respect to φ, by central differences.
  constexpr double h = 1e-6;
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const EulerZyx p = euler_from_C_b_n(rotation_from_vector(h * Eigen::Vector3d::Unit(i)) * C_b_n);
    const EulerZyx m = euler_from_C_b_n(rotation_from_vector(-h * Eigen::Vector3d::Unit(i)) * C_b_n);
    J.col(i) << wrap_pi(p.roll_rad - m.roll_rad), wrap_pi(p.pitch_rad - m.pitch_rad), wrap_pi(p.yaw_rad - m.yaw_rad);
    J.col(i) /= 2.0 * h;
  }
  return (J * P_phi * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}

FineMatrix initial_covariance(const FineStart& s, const FineModel& m, const SiteReference& ref, double lat_rad) {
  // The coarse level is the direction of the measured f̄, so a horizontal error δf tilts it by
  // δf/|f̄|, not δf/g: with an 80 mg vertical accelerometer bias the two differ by 8 %, and the
  // ZUPT then "observed" the unobservable horizontal biases (level σ 0.3° on a 2.3° error).
  const double f_norm = s.mean_f_ib_b.norm();
  const double g = f_norm > 0.0 ? f_norm : ref.g_mps2, W_cos = earth_rate_rad_s() * std::cos(lat_rad),
               tan_L = std::tan(lat_rad);
  const Eigen::Matrix3d& C = s.C_b_n;
  FineMatrix P = FineMatrix::Zero();
  P.block<3, 3>(kR, kR) = Eigen::Matrix3d::Identity() * 1e-6;  // the start defines the origin
  P.block<3, 3>(kV, kV) = Eigen::Matrix3d::Identity() * 1e-6;
  P.block<3, 3>(kBg, kBg) = Eigen::Matrix3d::Identity() * m.gyro.bias_sigma * m.gyro.bias_sigma;
  P.block<3, 3>(kBa, kBa) = Eigen::Matrix3d::Identity() * m.accel.bias_sigma * m.accel.bias_sigma;
  P.block<3, 3>(kSg, kSg) = Eigen::Matrix3d::Identity() * m.gyro.scale_sigma * m.gyro.scale_sigma;
  P.block<3, 3>(kSa, kSa) = Eigen::Matrix3d::Identity() * m.accel.scale_sigma * m.accel.scale_sigma;
  // φ = A_f δf_n + A_w δω_n (notes/alignment-limits.md, derived for our φ in docs/alignment.md).
  Eigen::Matrix3d A_f = Eigen::Matrix3d::Zero(), A_w = Eigen::Matrix3d::Zero();
  A_f(1, 0) = -1.0 / g;     // φ_E = −δf_N / g
  A_f(0, 1) = 1.0 / g;      // φ_N = δf_E / g
  A_f(2, 1) = -tan_L / g;   // φ_D gets −tan L δf_E / g through the levelling
  A_w(2, 1) = 1.0 / W_cos;  // φ_D = δω_E / (Ω cos L)
  // δf_n = C (δb_a + diag(f) δs_a), δω_n = C (δb_g + diag(ω) δs_g): the Jacobian on all 21 states.
  Eigen::Matrix<double, 3, kFineStates> J = Eigen::Matrix<double, 3, kFineStates>::Zero();
  J.block<3, 3>(0, kBa) = A_f * C;
  J.block<3, 3>(0, kSa) = A_f * C * s.mean_f_ib_b.asDiagonal();
  J.block<3, 3>(0, kBg) = A_w * C;
  J.block<3, 3>(0, kSg) = A_w * C * s.mean_omega_ib_b.asDiagonal();
  P.block<3, kFineStates>(kPhi, 0) = J * P;
  P.block<kFineStates, 3>(0, kPhi) = P.block<3, kFineStates>(kPhi, 0).transpose();
  P.block<3, 3>(kPhi, kPhi) = J * P * J.transpose();
  // The white noise averaged over the coarse window T.
  const double T = std::max(s.coarse_duration_s, 1e-3), k2 = s.noise_inflation * s.noise_inflation;
  const Eigen::Matrix3d N_f = Eigen::Matrix3d::Identity() * k2 * m.accel.white * m.accel.white / T;
  const Eigen::Matrix3d N_w = Eigen::Matrix3d::Identity() * k2 * m.gyro.white * m.gyro.white / T;
  P.block<3, 3>(kPhi, kPhi) += A_f * N_f * A_f.transpose() + A_w * N_w * A_w.transpose();
  P(kPhi, kPhi) += s.level_wander_rad * s.level_wander_rad;
  P(kPhi + 1, kPhi + 1) += s.level_wander_rad * s.level_wander_rad;
  return P;
}

DataGyroBias gyro_bias_from_means(const FineStart& s, const SiteReference& site, const TriadErrorModel& g) {
  DataGyroBias d;
  d.bias = s.mean_omega_ib_b - s.C_b_n.transpose() * site.omega_ie_n;
  const double T = std::max(s.coarse_duration_s, 1e-3), Omega = earth_rate_rad_s();
  d.sigma = std::sqrt(Omega * Omega + g.white * g.white / T + std::pow(kFlickerBiasFactor * g.bias_instability, 2));
  const double joint = std::hypot(g.bias_sigma, d.sigma);
  d.prior_violated = d.bias.cwiseAbs().maxCoeff() > kConsistencySigmas * joint;
  d.used = d.sigma < g.bias_sigma || d.prior_violated;
  return d;
}

namespace {

// The consistency test's checks after the run (fine.hpp FineConsistency): the sensor states
// against their priors and the fine level against the coarse one.
void check_states(FineConsistency& c, const FineVector& dx, const FineMatrix& P0) {
  static const char* const kNames[] = {"gyro bias", "accelerometer bias", "gyro scale factor",
                                       "accelerometer scale factor"};
  static const char* const kAxes = "xyz";
  for (int i = kBg; i < kFineStates; ++i) {
    const double sigma = std::sqrt(P0(i, i));
    const double ratio = sigma > 0.0 ? std::abs(dx[i]) / sigma : (dx[i] != 0.0 ? INFINITY : 0.0);
    if (!(ratio <= c.worst_state_sigmas)) {
      c.worst_state_sigmas = ratio;
      c.worst_state = std::string(kNames[(i - kBg) / 3]) + " " + kAxes[(i - kBg) % 3];
    }
  }
  if (!(c.worst_state_sigmas <= kConsistencySigmas)) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "the %s moved %.3g sigma of its prior (limit %.0f): sensor errors beyond the priors, or divergence",
                  c.worst_state.c_str(), c.worst_state_sigmas, kConsistencySigmas);
    c.failures.emplace_back(b);
  }
}

void check_level(FineConsistency& c, const Eigen::Matrix3d& C_coarse, const Eigen::Matrix3d& C_fine,
                 const FineMatrix& P0, const FineMatrix& P) {
  const Eigen::Vector3d d0 = C_coarse.row(2).transpose(), d1 = C_fine.row(2).transpose();  // down in b
  c.level_change_rad = std::atan2(d0.cross(d1).norm(), d0.dot(d1));
  const double level0 = std::sqrt(std::max(P0(kPhi, kPhi), P0(kPhi + 1, kPhi + 1)));
  const double level1 = std::sqrt(std::max(P(kPhi, kPhi), P(kPhi + 1, kPhi + 1)));
  c.level_change_limit_rad = kConsistencySigmas * std::hypot(level0, level1);
  if (!(c.level_change_rad <= c.level_change_limit_rad)) {
    char b[200];
    std::snprintf(b, sizeof b, "the fine level moved %.3g deg from the coarse level (limit %.3g deg, %.0f sigma)",
                  c.level_change_rad * 57.29577951308232, c.level_change_limit_rad * 57.29577951308232,
                  kConsistencySigmas);
    c.failures.emplace_back(b);
  }
}

}  // namespace

// The attitude the Jacobians are evaluated at: the analytic (TRIAD) solution of the long means,
// at which C·f̄ is exactly vertical and C·ω̄ has no east component. Any other start (the
// inertial-frame method, a disturbed base) leaves a spurious horizontal f in [f_n×] and a
// spurious east rate, through which the ZUPT and ECERU would "observe" the heading and the east
// gyro bias (measured: heading σ 0.4° under a 3.1° floor, the east bias 80 % below its prior).
Eigen::Matrix3d consistent_linearization(const FineStart& s) {
  const double fn = s.mean_f_ib_b.norm();
  if (!(fn > 0.0)) return s.C_b_n;
  const Eigen::Vector3d down_b = -s.mean_f_ib_b / fn;
  const Eigen::Vector3d e = down_b.cross(s.mean_omega_ib_b);
  if (!(e.norm() > 1e-3 * s.mean_omega_ib_b.norm())) return s.C_b_n;  // at a pole: no east to take
  const Eigen::Vector3d east_b = e.normalized();
  Eigen::Matrix3d C;
  C.row(0) = east_b.cross(down_b).transpose();  // north
  C.row(1) = east_b.transpose();
  C.row(2) = down_b.transpose();
  return C;
}

FineResult run_fine(const ImuLog& in, std::size_t first, const SiteReference& site, const FineStart& start,
                    const FineModel& model, const FineOptions& o) {
  if (!in.has_gyro() || !in.has_accel()) throw std::invalid_argument("run_fine: needs both triads");
  if (in.gyro_signal == Signal::kCounts || in.accel_signal == Signal::kCounts)
    throw std::invalid_argument("run_fine: calibrate raw counts first");
  if (in.gyro_signal != Signal::kRate || in.accel_signal != Signal::kRate)
    throw std::invalid_argument("run_fine: pass rates (to_rates)");
  if (first + 2 > in.size()) throw std::invalid_argument("run_fine: no samples after the coarse stage");
  const SiteReference& ref = site;
  const Eigen::Vector3d& w_ie = ref.omega_ie_n;
  const double block_s = 1.0 / o.update_rate_hz, dt_nominal = median_dt_s(in);

  Filter flt;
  flt.C = start.C_b_n;
  flt.bg = start.gyro_bias;
  // P0 and every Jacobian in the one consistent frame (see consistent_linearization).
  FineStart linear_start = start;
  linear_start.C_b_n = consistent_linearization(start);
  flt.P = initial_covariance(linear_start, model, ref, site.position.lat_rad);
  if (o.level_only) {
    const double phi_d =
        model.gyro.white * model.gyro.white / std::max(start.coarse_duration_s, 1e-3);  // white noise only
    flt.P.row(kPhi + 2).setZero();
    flt.P.col(kPhi + 2).setZero();
    flt.P(kPhi + 2, kPhi + 2) = phi_d;
  }
  const bool eceru = o.eceru && !o.level_only;
  FineResult res;
  res.level_only = o.level_only;
  res.P0 = flt.P;
  const FineVector q = process_psd(model);
  const double eceru_q = model.gyro.white * model.gyro.white;
  const double eceru_r_psd = eceru_q + o.eceru_extra_white * o.eceru_extra_white;

  Eigen::Vector3d w_sum = Eigen::Vector3d::Zero();
  // The Jacobians take f and ω from the coarse window's means, the very ones C_lin was built
  // from, not from block means: a block mean carries the noise the ECERU measures, and a
  // regressor built from measurement noise (H_sg = Ĉ_E diag(ω̄)) feeds the filter fictitious
  // information (measured: heading σ 20 % below the bias floor on IMU500 noise). Nor from means
  // that keep growing with the fine samples: on a disturbed base they drift away from C_lin, and
  // the heading σ fell 3 % under the floor in 30 s on the PSINS vehicle log.
  // First-estimate Jacobians (Huang, Mourikis & Roumeliotis 2008): F and H are evaluated at the
  // attitude the filter started from, not at each corrected estimate. As the heading estimate
  // moves by a fraction of a degree, a re-linearized "east" row of Ĉ sweeps over the observable
  // north direction and lends the unobservable east gyro bias information it does not have
  // (measured: its σ 5–9 % below the prior under flicker noise, the heading σ below the floor).
  const Eigen::Matrix3d C_lin = linear_start.C_b_n;
  const Eigen::Vector3d f_lin = start.mean_f_ib_b, w_lin = start.mean_omega_ib_b;
  double block_t = 0.0;
  std::size_t block_n = 0;
  double phi_block_t = -1.0, earth_turn_dt = -1.0;
  FineMatrix Phi, Qd;
  bool structured = false;
  Eigen::Matrix3d earth_turn = Eigen::Matrix3d::Identity();
  // NIS summed over windows of about 5 s (at least 10 updates): long enough that one noisy update
  // does not fail it, short enough that a divergence is not diluted by a long quiet log.
  FineConsistency& cons = res.consistency;
  const double update_interval_s = std::max(block_s, dt_nominal);  // a 1 Hz log updates once a second
  cons.window_updates = std::max<std::size_t>(10, static_cast<std::size_t>(std::llround(5.0 / update_interval_s)));
  const double dof_per_update = (o.zupt ? 3.0 : 0.0) + (eceru ? 1.0 : 0.0);
  double window_nis = 0.0;
  std::size_t window_n = 0;
  const auto close_window = [&] {
    if (window_n == 0 || dof_per_update == 0.0) return;
    const double limit = kInnovationVarianceTolerance *
                         detail::chi2_upper(dof_per_update * static_cast<double>(window_n), kConsistencySigmas);
    if (cons.window_nis_limit == 0.0 ||
        window_nis * cons.window_nis_limit > cons.worst_window_nis * limit) {  // the worst ratio
      cons.worst_window_nis = window_nis;
      cons.window_nis_limit = limit;
    }
    window_nis = 0.0;
    window_n = 0;
  };
  for (std::size_t k = first; k < in.size(); ++k) {
    const double dt = k == 0 ? dt_nominal : static_cast<double>(in.t_ns[k] - in.t_ns[k - 1]) * 1e-9;
    const ImuSample s = in.sample(k);
    const Eigen::Vector3d w = (s.gyro - flt.bg).cwiseQuotient(Eigen::Vector3d::Ones() + flt.sg);
    const Eigen::Vector3d f = (s.accel - flt.ba).cwiseQuotient(Eigen::Vector3d::Ones() + flt.sa);
    // NED strapdown at rest (Groves 2013 §5.4, ω_en = 0 for a static base); the Earth's turn
    // over one interval is the same for every interval of a uniform log.
    if (dt != earth_turn_dt) {
      earth_turn = rotation_from_vector(-w_ie * dt);
      earth_turn_dt = dt;
    }
    flt.C = earth_turn * flt.C * rotation_from_vector(w * dt);
    flt.v += (flt.C * f + ref.g_n - 2.0 * w_ie.cross(flt.v)) * dt;
    flt.r += flt.v * dt;
    w_sum += w;
    block_t += dt;
    ++block_n;
    if (block_t + 1e-9 < block_s && k + 1 < in.size()) continue;

    const Eigen::Vector3d w_mean = w_sum / static_cast<double>(block_n);
    if (block_t !=
        phi_block_t) {  // F depends on the interval only (first-estimate Jacobians): a uniform log computes it once
      const FineMatrix F = dynamics(C_lin, f_lin, w_lin, w_ie) * block_t;
      Phi = FineMatrix::Identity() + F + 0.5 * F * F;
      const FineMatrix Qc = q.asDiagonal();
      Qd = Qc * block_t + 0.5 * (F * Qc + Qc * F.transpose()) * block_t;
      phi_block_t = block_t;
      structured = detail::moves_navigation_states_only(Phi);
    }
    flt.P = detail::propagate_covariance(Phi, flt.P, structured) + Qd;

    Eigen::Matrix<double, 4, kFineStates> H = Eigen::Matrix<double, 4, kFineStates>::Zero();
    Eigen::Matrix<double, 4, 1> z = Eigen::Matrix<double, 4, 1>::Zero();
    Eigen::Matrix<double, 4, 4> R = Eigen::Matrix<double, 4, 4>::Identity();
    Eigen::Matrix<double, kFineStates, 4> M = Eigen::Matrix<double, kFineStates, 4>::Zero();
    if (o.zupt) {  // eqs. 5–6
      H.block<3, 3>(0, kV).setIdentity();
      z.head<3>() = flt.v;
      R.block<3, 3>(0, 0) *= o.zupt_sigma_mps * o.zupt_sigma_mps;
    } else {
      R.block<3, 3>(0, 0) *= 1e12;  // no information
    }
    if (eceru) {  // eqs. 7–8: the true east rate of a static base is 0
      H(3, kPhi + 0) = w_ie.z();
      H(3, kPhi + 2) = -w_ie.x();
      H.block<1, 3>(3, kBg) = C_lin.row(1);
      H.block<1, 3>(3, kSg) = C_lin.row(1).cwiseProduct(w_lin.transpose());
      z(3) = flt.C.row(1).dot(w_mean);
      R(3, 3) = eceru_r_psd / block_t;
      M(kPhi + 1, 3) = -eceru_q;  // w_φ = −Ĉ ∫n dt and v = Ĉ_E n̄ share the white rate noise
    } else {
      R(3, 3) = 1e12;
    }
    double nis = 0.0;
    flt.reset(correlated_update<4>(flt.P, H, z, R, M, nis));
    ++res.updates;
    window_nis += nis;
    if (++window_n == cons.window_updates) close_window();

    FineSample hs;
    hs.t_s = static_cast<double>(in.t_ns[k] - in.t_ns.front()) * 1e-9;  // exact at GPS/Unix epochs
    hs.euler_nb = euler_from_C_b_n(flt.C);
    hs.euler_sigma_rad = euler_sigma(flt.C, flt.P.block<3, 3>(kPhi, kPhi));
    res.history.push_back(hs);
    w_sum.setZero();
    block_t = 0.0;
    block_n = 0;
    // Keep Ĉ orthonormal against rounding.
    flt.C = Eigen::Quaterniond(flt.C).normalized().toRotationMatrix();
  }
  if (res.history.empty()) throw InsufficientDataError("the fine stage has less than one update interval of data");
  if (window_n * 2 >= cons.window_updates || res.updates < cons.window_updates)
    close_window();  // a last half window counts

  res.C_b_n = flt.C;
  res.euler_nb = res.history.back().euler_nb;
  res.euler_sigma_rad = res.history.back().euler_sigma_rad;
  res.gyro_bias = flt.bg;
  res.accel_bias = flt.ba;
  res.gyro_scale = flt.sg;
  res.accel_scale = flt.sa;
  res.gyro_bias_sigma = flt.P.block<3, 3>(kBg, kBg).diagonal().cwiseSqrt();
  res.accel_bias_sigma = flt.P.block<3, 3>(kBa, kBa).diagonal().cwiseSqrt();
  res.velocity_n = flt.v;
  res.P = flt.P;
  res.duration_s = static_cast<double>(in.t_ns.back() - in.t_ns[first]) * 1e-9;
  const auto combo = [&](const char* name, int block, int row) {
    FineVector h = FineVector::Zero();
    h.segment<3>(block) = C_lin.row(row).transpose();  // the frame in which these are exactly unobservable
    res.unobservable.push_back({name, std::sqrt(h.dot(res.P0 * h)), std::sqrt(h.dot(res.P * h))});
  };
  combo("gyro_bias_east", kBg, 1);
  combo("accel_bias_north", kBa, 0);
  combo("accel_bias_east", kBa, 1);
  if (o.level_only) {
    // Without a heading the horizontal Earth rate cannot be placed: the gyro bias stays known only
    // as well as the start knew it (the filter, its heading frozen, would read the absent drift as
    // knowledge of the east bias). Its σ and the east bias' posterior keep the prior.
    res.gyro_bias_sigma = res.gyro_bias_sigma.cwiseMax(res.P0.block<3, 3>(kBg, kBg).diagonal().cwiseSqrt());
    res.unobservable.front().posterior_sigma =
        std::max(res.unobservable.front().posterior_sigma, res.unobservable.front().prior_sigma);
  }

  if (!(cons.worst_window_nis <= cons.window_nis_limit)) {
    char b[200];
    std::snprintf(
        b, sizeof b,
        "the innovations' NIS over %zu updates reached %.4g against a bound of %.4g (chi-square at %.0f sigma, "
        "innovations up to twice their predicted sigma)",
        cons.window_updates, cons.worst_window_nis, cons.window_nis_limit, kConsistencySigmas);
    cons.failures.emplace_back(b);
  }
  FineVector dx = FineVector::Zero();
  dx.segment<3>(kBg) = flt.bg - start.gyro_bias;
  dx.segment<3>(kBa) = flt.ba;
  dx.segment<3>(kSg) = flt.sg;
  dx.segment<3>(kSa) = flt.sa;
  check_states(cons, dx, res.P0);
  check_level(cons, start.C_b_n, flt.C, res.P0, res.P);
  if (!flt.C.allFinite() || !flt.P.allFinite())
    cons.failures.emplace_back("the filter's state or covariance is not finite");
  cons.ok = cons.failures.empty();
  return res;
}

}  // namespace inswb::align
