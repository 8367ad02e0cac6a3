#pragma once
// Fine alignment: a 21-state error-state EKF on a static base (paper §2.4, eqs. 5–8;
// docs/alignment.md "Fine alignment"). States, in the paper's order:
//   x = [δr (3, NED m), δv (3, NED m/s), φ (3, rad), δb_g (3), δb_a (3), δs_g (3), δs_a (3)]
// with the attitude error defined by Ĉ_b_n = (I − [φ×]) C_b_n and sensor errors
// δω = ω̂ − ω = δb_g + diag(ω) δs_g, δf = f̂ − f = δb_a + diag(f) δs_a (Groves 2013 §14.2 for the
// psi-angle model):
//   δṙ = δv,  δv̇ = (Ĉ f) × φ + Ĉ δf − 2 ω_ie × δv,  φ̇ = −ω_ie × φ − Ĉ δω,
//   biases a random constant (the residual turn-on bias) driven by the bias-instability
//   Gauss–Markov noise, scale factors constant.
// Updates: ZUPT z = v̂ (eqs. 5–6) and the east-channel Earth-rotation update z = (Ĉ ω̄)_E (eqs. 7–8,
// in rad/s, not degrees per sample), with H_φ = (ω_D, 0, −ω_N) and H_bg = Ĉ row E. The ECERU rate
// is the block mean of the very gyro samples that propagated φ over the block, so its noise is
// correlated with the process noise; the update uses the correlated-noise gain (Simon 2006, §7.1).
#include <Eigen/Core>
#include <inswb/align/coarse.hpp>
#include <inswb/devices/imu_log.hpp>
#include <inswb/devices/site.hpp>
#include <string>
#include <vector>

namespace inswb::align {

inline constexpr int kFineStates = 21;
using FineVector = Eigen::Matrix<double, kFineStates, 1>;
using FineMatrix = Eigen::Matrix<double, kFineStates, kFineStates>;

/// A flicker floor B leaves the bias, at any moment, about 1.75 B off its long-run value
/// (measured on the simulator's flicker: 0.52 deg/h RMS over 240 s for B = 0.3 deg/h), and it
/// wanders within the alignment; a calibration made at another time removes neither. 2.5 B, with
/// the Gauss–Markov driving noise at τ = 300 s, made the heading σ honest over Monte Carlo runs of
/// that flicker (docs/alignment.md); B alone left it 2.2× too confident.
inline constexpr double kFlickerBiasFactor = 2.5;

/// Stochastic model of one triad, SI, after calibration (1σ).
struct TriadErrorModel {
  double white = 0.0;       // ARW [rad/s/√Hz] or VRW [m/s²/√Hz]
  double bias_sigma = 0.0;  // residual turn-on bias, the prior [rad/s, m/s²]
  /// Bias instability B as a Gauss–Markov process of σ = B and correlation time τ: its driving
  /// noise 2B²/τ enters, its decay does not, because the same state carries the constant turn-on
  /// bias; a decaying bias would let the filter believe the unobservable east gyro bias forgets
  /// itself and report a heading below the ε_E/(Ω cos L) floor (docs/alignment.md).
  double bias_instability = 0.0;
  double bias_tau_s = 300.0;
  double scale_sigma = 1e-3;  // residual scale factor (1000 ppm when nothing better is known)
};

struct FineModel {
  TriadErrorModel gyro;
  TriadErrorModel accel;
};

struct FineOptions {
  double update_rate_hz = 10.0;  // covariance propagation, updates and history (mechanization: every sample)
  double zupt_sigma_mps = 1e-3;  // velocity of the "static" base: sway, settling
  bool zupt = true;
  bool eceru = true;
  /// Extra rate noise on the ECERU beyond the gyro's white noise (sway seen by the gyros) [rad/s/√Hz].
  double eceru_extra_white = 0.0;
  /// Levelling only, for a heading the gyros cannot determine: no ECERU, and the heading error
  /// kept out of the linear model (its P0 row decoupled, white noise only). A heading σ of tens of
  /// degrees in a small-angle filter let every ECERU update turn the heading by ~20° and the
  /// resets drag the level with it (an uncalibrated consumer MEMS diverged to a 110° roll).
  bool level_only = false;
};

/// Where the fine stage starts: the coarse attitude and what the coarse stage averaged.
struct FineStart {
  Eigen::Matrix3d C_b_n = Eigen::Matrix3d::Identity();
  double coarse_duration_s = 0.0;  // averaging time T of the coarse solution
  Eigen::Vector3d mean_f_ib_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_omega_ib_b = Eigen::Vector3d::Zero();
  double noise_inflation = 1.0;  // ≥ 1 on a disturbed base
  /// The gyro bias the filter starts from [rad/s]; its 1σ is the model's gyro bias_sigma.
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  /// How far a disturbed base's level wandered during the coarse window (1 s means of f) [rad]:
  /// the coarse level, a mean over that wander, is uncertain by as much.
  double level_wander_rad = 0.0;
};

/// What the coarse means say about the gyro bias on a static base, where ω̄ = b + C_n_b ω_ie_n:
/// b̂ = ω̄ − Ĉ_n_b ω_ie_n. The coarse heading may be wrong by anything when the bias swamps the
/// Earth rate, so b̂ is known only to within the Earth rate's horizontal part (≤ Ω per axis),
/// plus the white noise averaged over the coarse window and the bias instability's wander.
struct DataGyroBias {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // b̂ [rad/s]
  double sigma = 0.0;                              // its 1σ per axis [rad/s]
  /// The prior's σ is larger than the data's, or the data lie beyond kConsistencySigmas of the
  /// prior (a wrong grade or profile): the filter starts from b̂ with σ instead of 0 under a prior
  /// it violates (an uncalibrated consumer MEMS at several °/s against a 1000 °/h prior diverged
  /// to a 90–180° roll with a 2° σ).
  bool used = false;
  bool prior_violated = false;
};
DataGyroBias gyro_bias_from_means(const FineStart& start, const SiteReference& site, const TriadErrorModel& gyro);

/// How far a consistent filter's statistics may stray before the result is rejected: 6σ (a false
/// alarm once in 5e8 tests).
inline constexpr double kConsistencySigmas = 6.0;
/// The NIS bound allows innovations up to twice their predicted σ (4× their variance) beyond that
/// 6σ tail: a bias-instability model of one Gauss–Markov time constant under-predicts a consumer
/// MEMS' flicker at 1 Hz (worst 10 s window 1.5× the plain χ² bound over 600 s, the level still
/// within its σ), while a divergence or a moved base exceeds it by orders of magnitude (1e6–1e12).
inline constexpr double kInnovationVarianceTolerance = 4.0;

/// The fine stage's own consistency test (DESIGN "alignment.json"): the updates' normalized
/// innovations (NIS) summed over windows against their χ² bound, the sensor states against their
/// priors, and the fine level against the coarse one. A failed test means the linearized model
/// does not describe the data (divergence, a base that moved, sensor errors beyond the priors):
/// such a result is never reported as an attitude.
struct FineConsistency {
  bool ok = true;
  std::vector<std::string> failures;  // one line each, for the user
  std::size_t window_updates = 0;     // updates per NIS window
  double worst_window_nis = 0.0;      // the largest windowed NIS sum ...
  double window_nis_limit = 0.0;      // ... and its bound (χ² at kConsistencySigmas)
  double worst_state_sigmas = 0.0;    // the largest |x̂ − x0| / σ0 of the sensor states
  std::string worst_state;
  double level_change_rad = 0.0;  // angle between the coarse and the fine down vectors
  double level_change_limit_rad = 0.0;
};

struct FineSample {
  double t_s = 0.0;  // from the first sample of the log passed in
  EulerZyx euler_nb;
  Eigen::Vector3d euler_sigma_rad = Eigen::Vector3d::Zero();
};

/// Prior and posterior 1σ of a combination of states the static base cannot observe.
struct StateObservability {
  const char* name = "";
  double prior_sigma = 0.0;
  double posterior_sigma = 0.0;
};

struct FineResult {
  Eigen::Matrix3d C_b_n = Eigen::Matrix3d::Identity();
  EulerZyx euler_nb;
  Eigen::Vector3d euler_sigma_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), gyro_bias_sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero(), accel_bias_sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero(), accel_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_n = Eigen::Vector3d::Zero();
  FineMatrix P0 = FineMatrix::Zero(), P = FineMatrix::Zero();
  std::vector<FineSample> history;
  std::vector<StateObservability> unobservable;  // east gyro bias, north and east accel bias (n frame)
  double duration_s = 0.0;
  std::size_t updates = 0;
  bool level_only = false;  // run without the ECERU and the heading (FineOptions::level_only)
  FineConsistency consistency;
};

/// The initial covariance the coarse stage leaves (docs/alignment.md): the attitude error is
/// a function of the very sensor errors the filter estimates, φ_E = −δf_N/g, φ_N = δf_E/g,
/// φ_D = δω_E/(Ω cos L) − tan L δf_E/g (δf, δω resolved in n), plus the white-noise averages over T.
/// Leaving out that correlation would let the ECERU "observe" the east gyro bias and report an
/// overconfident heading.
FineMatrix initial_covariance(const FineStart& start, const FineModel& model, const SiteReference& ref, double lat_rad);

/// Runs the filter over log samples [first, end) (rates; both triads), calibration already applied.
/// Throws std::invalid_argument for a log without both triads, counts, or less than one update interval.
FineResult run_fine(const ImuLog& log, std::size_t first, const SiteReference& site, const FineStart& start,
                    const FineModel& model, const FineOptions& options = {});

/// The 1σ of (roll, pitch, yaw) from the covariance of φ at the attitude C_b_n.
Eigen::Vector3d euler_sigma(const Eigen::Matrix3d& C_b_n, const Eigen::Matrix3d& P_phi);

namespace detail {
/// The p-quantile of χ² with k degrees of freedom for a standard normal deviate z (Wilson and
/// Hilferty 1931); relative error below 1e-3 at k ≥ 10 and z ≤ 6.
double chi2_upper(double dof, double z);
/// True when Φ leaves the 12 bias and scale-factor states as they are (its last 12 rows [0 I]).
bool moves_navigation_states_only(const FineMatrix& Phi);
/// Φ P Φᵀ for a symmetric P; with `structured` (Φ as above) from its 9×9 and 9×12 blocks only.
FineMatrix propagate_covariance(const FineMatrix& Phi, const FineMatrix& P, bool structured);
}  // namespace detail

}  // namespace inswb::align
