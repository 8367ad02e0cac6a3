// Fine alignment (21-state EKF): exact on noise-free data, the textbook bias limits with the signs
// of our conventions, unobservable states keeping their priors, and σ honest over Monte Carlo runs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <inswb/align/model.hpp>
#include <inswb/align/pipeline.hpp>
#include <inswb/devices/det_math.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"

namespace inswb::align {
namespace {

using testsupport::ScenarioBuilder;
using units::deg_to_rad;
using units::rad_to_deg;

const double kArw = units::deg_rth_to_rad_s_rthz(0.007);  // paper Table 1 (IMU500)
const double kVrw = units::mps_rth_to_mps2_rthz(0.0288);
const double kGyroBias = units::deg_h_to_rad_s(0.3);
const double kAccelBias = units::ug_to_mps2(20.0);

FineModel imu500_model() {
  FineModel m;
  m.gyro = {kArw, kGyroBias, kGyroBias, 300.0, 1e-3};
  m.accel = {kVrw, kAccelBias, kAccelBias, 300.0, 1e-3};
  return m;
}

Geodetic site_of(double lat_deg) { return {deg_to_rad(lat_deg), deg_to_rad(120.2), 50.0}; }

SimulationConfig session(const EulerZyx& e, double lat_deg, double duration_s, double rate_hz) {
  return ScenarioBuilder().at_rate_hz(rate_hz).static_for_s(duration_s).at_site(site_of(lat_deg)).attitude(e).config();
}

AlignmentOptions fast_options() {
  AlignmentOptions o;
  o.taps = 201;
  return o;
}

double yaw_error(const FineResult& f, double yaw_true) { return wrap_pi(f.euler_nb.yaw_rad - yaw_true); }

TEST(Fine, TheBlockCovariancePropagationIsTheDenseProduct) {
  // Φ = [A B; 0 I] as the filter's dynamics give it, P symmetric positive definite and badly
  // scaled (1e-14 to 1 on the diagonal, like biases against tilts).
  FineMatrix Phi = FineMatrix::Identity();
  Phi.topRows<9>() += 0.05 * Eigen::Matrix<double, 9, kFineStates>::Random();
  const FineMatrix R = FineMatrix::Random();
  FineVector scale;
  for (int i = 0; i < kFineStates; ++i) scale(i) = std::pow(10.0, -14.0 * i / (kFineStates - 1));
  const FineMatrix S = scale.asDiagonal() * (R * R.transpose() + FineMatrix::Identity()) * scale.asDiagonal();
  const FineMatrix P = 0.5 * (S + S.transpose());  // exactly symmetric, as a covariance
  ASSERT_TRUE(detail::moves_navigation_states_only(Phi));
  const FineMatrix dense = Phi * P * Phi.transpose();
  const FineMatrix fast = detail::propagate_covariance(Phi, P, true);
  // Each element is a sum of at most 21·21 products of magnitude ≤ |Φ|²·max|P_ij|: rounding only.
  for (int i = 0; i < kFineStates; ++i)
    for (int j = 0; j < kFineStates; ++j)
      EXPECT_NEAR(fast(i, j), dense(i, j), 1e-13 * std::sqrt(dense(i, i) * dense(j, j))) << i << "," << j;
  EXPECT_EQ(fast, fast.transpose()) << "symmetric to the last bit, as P is";
  Phi(15, 2) = 1e-3;  // a bias row that moves: not the structured case
  EXPECT_FALSE(detail::moves_navigation_states_only(Phi));
  EXPECT_EQ(detail::propagate_covariance(Phi, P, false), Phi * P * Phi.transpose());
}

TEST(Fine, NoiseFreeKeepsTheTruthAtLargeTiltsYawNear180AndSouthernLatitudes) {
  for (double lat : {-45.0, 23.0, 60.0}) {
    for (const EulerZyx& e : {EulerZyx{deg_to_rad(30), deg_to_rad(-20), deg_to_rad(179.9)},
                              EulerZyx{deg_to_rad(-40), deg_to_rad(35), deg_to_rad(-179.9)},
                              EulerZyx{deg_to_rad(1), deg_to_rad(2), deg_to_rad(45)}}) {
      const Simulation sim = simulate(session(e, lat, 60.0, 100.0));
      const AlignmentResult r = align_static(sim.log, site_reference(site_of(lat)), imu500_model(), fast_options());
      const Eigen::Matrix3d C_true = C_b_n_from_euler(e);
      // Attitude to 1e-6° (issue 5). What remains is the 1e-8 rad by which normal gravity at 50 m
      // leans off the ellipsoid normal: the coarse levelling takes f for the vertical.
      EXPECT_LT(Eigen::AngleAxisd(r.fine.C_b_n * C_true.transpose()).angle(), deg_to_rad(1e-6))
          << "lat " << lat << " yaw " << rad_to_deg(e.yaw_rad);
      EXPECT_LT(r.fine.velocity_n.norm(), 1e-6);
      EXPECT_GT(r.fine.updates, 400u);
    }
  }
}

TEST(Fine, EceruPullsAKnownHeadingErrorBackWithTheRightSign) {
  // Noise-free, level, facing 30°, at 23° N; the filter starts 0.5° off in heading. Only the
  // sign convention Ĉ = (I − [φ×]) C with H_φ = (ω_D, 0, −ω_N) brings it back.
  const EulerZyx e{0.0, 0.0, deg_to_rad(30.0)};
  const Simulation sim = simulate(session(e, 23.0, 300.0, 100.0));
  const Geodetic site = site_of(23.0);
  FineStart start;
  start.C_b_n = C_b_n_from_euler({0.0, 0.0, deg_to_rad(30.5)});
  start.coarse_duration_s = 1.0;  // a loose prior: the noise term dominates the initial heading σ
  start.mean_f_ib_b = static_f_ib_b(C_b_n_from_euler(e), sim.truth.reference);
  start.mean_omega_ib_b = static_omega_ib_b(C_b_n_from_euler(e), sim.truth.reference);
  FineModel m = imu500_model();
  m.gyro.bias_sigma = units::deg_h_to_rad_s(0.01);  // so that the heading is recoverable
  const FineResult f = run_fine(to_rates(sim.log), 0, site_reference(site), start, m);
  EXPECT_NEAR(rad_to_deg(yaw_error(f, e.yaw_rad)), 0.0, 0.05);
  // And the history shows a monotone approach from the 0.5° start.
  EXPECT_GT(std::abs(rad_to_deg(wrap_pi(f.history.front().euler_nb.yaw_rad - e.yaw_rad))), 0.3);
}

TEST(Fine, EastGyroBiasMovesTheHeadingByMinusEpsilonOverOmegaCosLAndTheFilterKnowsItCannotSeeIt) {
  // Level and facing north: body y is east. An east bias ε is indistinguishable from a heading
  // error of −ε/(Ω cos L) (notes/alignment-limits.md); the EKF can neither remove it nor claim to.
  const double lat = deg_to_rad(23.0);
  SimulationConfig c = session({0.0, 0.0, 0.0}, 23.0, 300.0, 100.0);
  c.errors.gyro.bias = Eigen::Vector3d(0.0, kGyroBias, 0.0);
  const Simulation sim = simulate(c);
  const AlignmentResult r = align_static(sim.log, site_reference(site_of(23.0)), imu500_model(), fast_options());
  const double expected = -std::atan(kGyroBias / (earth_rate_rad_s() * std::cos(lat)));  // −1.2415°
  EXPECT_NEAR(yaw_error(r.fine, 0.0), expected, 0.01 * std::abs(expected));
  EXPECT_NEAR(rad_to_deg(expected), -1.2415, 5e-4);
  // Reported heading σ ≥ the bias floor σ_ε/(Ω cos L) = 1.2415° for the 0.3 °/h prior.
  EXPECT_GT(r.fine.euler_sigma_rad.z(), 0.98 * std::abs(expected));
  EXPECT_LT(r.fine.euler_sigma_rad.z(), 1.1 * std::abs(expected));
  ASSERT_EQ(r.fine.unobservable.size(), 3u);
  for (const auto& s : r.fine.unobservable) EXPECT_GT(s.posterior_sigma, s.prior_sigma * (1.0 - 1e-9)) << s.name;
}

TEST(Fine, NorthAccelBiasTiltsByNablaOverGAndTheLevellingSigmaIsTheBiasFloor) {
  SimulationConfig c = session({0.0, 0.0, 0.0}, 23.0, 200.0, 100.0);
  c.errors.accel.bias = Eigen::Vector3d(kAccelBias, 0.0, 0.0);
  const Simulation sim = simulate(c);
  const AlignmentResult r = align_static(sim.log, site_reference(site_of(23.0)), imu500_model(), fast_options());
  const double g = sim.truth.reference.g_mps2;
  EXPECT_NEAR(r.fine.euler_nb.pitch_rad, std::atan(kAccelBias / g), 1e-7);  // 4.13″ nose up
  // σ ≥ the bias floor ∇/g, grown a little by the bias-instability drive over the run.
  EXPECT_GT(r.fine.euler_sigma_rad.y(), kAccelBias / g);
  EXPECT_LT(r.fine.euler_sigma_rad.y(), 1.5 * kAccelBias / g);
}

struct McOutcome {
  Eigen::Vector3d z_rms = Eigen::Vector3d::Zero();
  Eigen::Vector3d z_max = Eigen::Vector3d::Zero();
  int runs = 0;
  double min_yaw_sigma_over_floor = 1e300;
  double min_unobservable_ratio = 1e300;
};

// IMU500 noise (white and flicker bias instability) with turn-on biases drawn from the priors the
// filter is told, random attitudes and outliers: the normalized final errors must be N(0, 1).
McOutcome monte_carlo(double lat_deg, int runs, CoarseMethod method = CoarseMethod::kAuto, double duration_s = 240.0,
                      double vibration_hz = 0.0) {
  McOutcome out;
  for (int i = 0; i < runs; ++i) {
    det::Rng rng(1000 + i);
    const EulerZyx e{deg_to_rad(40.0 * (rng.uniform() - 0.5)), deg_to_rad(40.0 * (rng.uniform() - 0.5)),
                     deg_to_rad(360.0 * rng.uniform() - 180.0)};
    SimulationConfig c = session(e, lat_deg, duration_s, 200.0);
    c.seed = 77 + i;
    if (vibration_hz > 0.0) {  // a disturbed base: vibration far above the noise (the disturbance check's trigger)
      c.vibration.fundamental_hz = vibration_hz;
      c.vibration.gyro_amplitude = Eigen::Vector3d::Constant(units::deg_s_to_rad_s(0.05));
      c.vibration.accel_amplitude = Eigen::Vector3d::Constant(0.05);
    }
    c.gyro_noise.white = kArw;
    c.accel_noise.white = kVrw;
    c.gyro_noise.bias_instability = 0.2 * kGyroBias;  // drift over the run, within the GM model
    c.accel_noise.bias_instability = 0.2 * kAccelBias;
    for (int a = 0; a < 3; ++a) {
      c.errors.gyro.bias[a] = kGyroBias * rng.gaussian();
      c.errors.accel.bias[a] = kAccelBias * rng.gaussian();
      c.errors.gyro.scale_factor[a] = 1e-3 * rng.gaussian();   // the 1000 ppm prior: at 20° of tilt
      c.errors.accel.scale_factor[a] = 1e-3 * rng.gaussian();  // it outweighs the 20 µg bias
    }
    c.outliers = {1e-4, 0.05, 2.0};
    const Simulation sim = simulate(c);
    AlignmentOptions o = fast_options();
    o.method = method;
    const AlignmentResult r = align_static(sim.log, site_reference(site_of(lat_deg)), imu500_model(), o);
    // Never below the floor the east gyro bias sets, and the unobservable keep their priors.
    const double floor = kGyroBias / (earth_rate_rad_s() * std::cos(deg_to_rad(lat_deg)));
    out.min_yaw_sigma_over_floor = std::min(out.min_yaw_sigma_over_floor, r.fine.euler_sigma_rad.z() / floor);
    for (const auto& u : r.fine.unobservable)
      out.min_unobservable_ratio = std::min(out.min_unobservable_ratio, u.posterior_sigma / u.prior_sigma);
    const EulerZyx& est = r.fine.euler_nb;
    const Eigen::Vector3d err(wrap_pi(est.roll_rad - e.roll_rad), wrap_pi(est.pitch_rad - e.pitch_rad),
                              wrap_pi(est.yaw_rad - e.yaw_rad));
    const Eigen::Vector3d z = err.cwiseQuotient(r.fine.euler_sigma_rad);
    out.z_rms += z.cwiseAbs2();
    out.z_max = out.z_max.cwiseMax(z.cwiseAbs());
    ++out.runs;
  }
  out.z_rms = (out.z_rms / out.runs).cwiseSqrt();
  return out;
}

TEST(Fine, SigmaIsHonestOverMonteCarloRunsNorthAndSouth) {
  // 24 runs: the RMS of N(0, 1) values lies in [0.66, 1.31] with 99 % probability (χ²₂₄).
  for (double lat : {23.0, -35.0}) {
    const McOutcome mc = monte_carlo(lat, 24);
    for (int a = 0; a < 3; ++a) {
      RecordProperty("z_rms_lat" + std::to_string(static_cast<int>(lat)) + "_axis" + std::to_string(a),
                     std::to_string(mc.z_rms[a]));
      EXPECT_GT(mc.z_rms[a], 0.66) << "lat " << lat << " axis " << a;
      EXPECT_LT(mc.z_rms[a], 1.31) << "lat " << lat << " axis " << a;
      EXPECT_LT(mc.z_max[a], 4.0) << "lat " << lat << " axis " << a;
    }
  }
}

TEST(Fine, DisturbedBasePathIsHonestOnShortAndLongLogs) {
  // The inertial-frame coarse method, then the EKF on what is left (10 % of the log by default),
  // on a quiet and on a vibrating base, 60 s and 240 s: normalized errors N(0, 1) over 24 runs
  // ([0.66, 1.31] with 99 % probability), the heading σ never under the east-bias floor, and the
  // east gyro bias and the horizontal accelerometer biases keeping their priors within 5 %. Before
  // the Jacobians were taken at one consistent attitude, the heading σ was 0.4° under a 3.1° floor.
  struct Case {
    double duration_s, vibration_hz;
  };
  for (const Case& k : {Case{60.0, 0.0}, Case{240.0, 0.0}, Case{240.0, 25.0}}) {
    const McOutcome mc = monte_carlo(23.0, 24, CoarseMethod::kInertial, k.duration_s, k.vibration_hz);
    const std::string tag =
        std::to_string(static_cast<int>(k.duration_s)) + "s_" + std::to_string(static_cast<int>(k.vibration_hz)) + "Hz";
    for (int a = 0; a < 3; ++a) {
      RecordProperty("z_rms_inertial_" + tag + "_axis" + std::to_string(a), std::to_string(mc.z_rms[a]));
      EXPECT_GT(mc.z_rms[a], 0.66) << tag << " axis " << a;
      EXPECT_LT(mc.z_rms[a], 1.31) << tag << " axis " << a;
      EXPECT_LT(mc.z_max[a], 4.0) << tag << " axis " << a;
    }
    EXPECT_GT(mc.min_yaw_sigma_over_floor, 0.99) << tag;
    EXPECT_GT(mc.min_unobservable_ratio, 0.95) << tag;
  }
}

TEST(Fine, RefusesWhatItCannotUse) {
  const Simulation sim = simulate(session({0, 0, 0}, 23.0, 20.0, 100.0));
  FineStart start;
  EXPECT_THROW(run_fine(ImuLog{}, 0, site_reference(site_of(23.0)), start, imu500_model()), std::invalid_argument);
  EXPECT_THROW(run_fine(sim.log, sim.log.size() - 1, site_reference(site_of(23.0)), start, imu500_model()),
               std::invalid_argument);
  AlignmentOptions o = fast_options();
  o.coarse.fixed_duration_s = 30.0;  // longer than the log
  EXPECT_THROW(align_static(sim.log, site_reference(site_of(23.0)), imu500_model(), o), InsufficientDataError);
}

}  // namespace
}  // namespace inswb::align

namespace inswb::align {
namespace {

TEST(Fine, ObservableBiasesConvergeOnNoiseFreeData) {
  // The north gyro bias and the vertical accelerometer error are observable on a static base
  // (Jiang & Lin 1992): the filter must find them; the east gyro bias it must leave alone.
  SimulationConfig c;
  c.rate_hz = 100;
  c.duration_s = 600;
  c.site = {deg_to_rad(23.0), 0.0, 30.0};
  c.errors.gyro.bias = Eigen::Vector3d(units::deg_h_to_rad_s(0.8), 0.0, units::deg_h_to_rad_s(0.3));
  c.errors.accel.bias = Eigen::Vector3d(0.0, 0.0, units::ug_to_mps2(60.0));
  const Simulation sim = simulate(c);
  FineModel m;
  m.gyro = {kArw, kGyroBias, kGyroBias, 300.0, 1e-3};
  m.accel = {kVrw, kAccelBias, kAccelBias, 300.0, 1e-3};
  AlignmentOptions o;
  o.taps = 201;
  const AlignmentResult r = align_static(sim.log, site_reference(c.site), m, o);
  EXPECT_NEAR(units::rad_s_to_deg_h(r.fine.gyro_bias.x()), 0.8, 0.02);
  EXPECT_NEAR(units::rad_s_to_deg_h(r.fine.gyro_bias.y()), 0.0, 0.02);
  // The down gyro bias shows only as a heading drift, ε_D T = 0.05° over 600 s: too slow to be
  // learnt here, but it must stay within the heading σ the filter reports, and the vertical
  // accelerometer error is absorbed by bias and scale factor together (f_z s_az + ∇_z).
  EXPECT_LT(std::abs(rad_to_deg(r.fine.euler_nb.yaw_rad)), 0.3 * 600.0 / 3600.0 + 1e-3);  // ε_D [deg/h] · T [h]
  EXPECT_GT(r.fine.euler_sigma_rad.z(), std::abs(r.fine.euler_nb.yaw_rad));
  EXPECT_NEAR(r.fine.accel_bias.z() - r.fine.accel_scale.z() * sim.truth.reference.g_mps2, units::ug_to_mps2(60.0),
              units::ug_to_mps2(1.0));
}

}  // namespace
}  // namespace inswb::align

namespace inswb::align {
namespace {

TEST(Fine, EngineVibrationIsFilteredAndTheAttitudeStaysInsideItsSigma) {
  // An idling engine (25 Hz and its harmonic) on the IMU500, as the paper's car: the 5 Hz sinc
  // removes it, the base stays "quiet" for the disturbance check, and the errors stay within 3σ.
  const EulerZyx e{deg_to_rad(5.0), deg_to_rad(-3.0), deg_to_rad(120.0)};
  SimulationConfig c = session(e, 23.0, 240.0, 200.0);
  c.seed = 3;
  c.gyro_noise.white = kArw;
  c.accel_noise.white = kVrw;
  c.vibration.fundamental_hz = 25.0;
  c.vibration.harmonics = {1.0, 0.4};
  c.vibration.gyro_amplitude = Eigen::Vector3d(0.02, 0.02, 0.01);  // rad/s
  c.vibration.accel_amplitude = Eigen::Vector3d(0.5, 0.5, 1.0);    // m/s²
  const Simulation sim = simulate(c);
  const AlignmentResult r = align_static(sim.log, site_reference(site_of(23.0)), imu500_model(), fast_options());
  ASSERT_TRUE(r.disturbance.has_value());
  EXPECT_FALSE(r.disturbance->disturbed);
  EXPECT_EQ(r.method, CoarseMethod::kAnalytic);
  const EulerZyx& est = r.fine.euler_nb;
  EXPECT_NEAR(est.roll_rad, e.roll_rad, 3.0 * r.fine.euler_sigma_rad.x());
  EXPECT_NEAR(est.pitch_rad, e.pitch_rad, 3.0 * r.fine.euler_sigma_rad.y());
  EXPECT_NEAR(wrap_pi(est.yaw_rad - e.yaw_rad), 0.0, 3.0 * r.fine.euler_sigma_rad.z());
  // Without biases the heading error is the noise term alone, far inside the bias floor.
  EXPECT_LT(std::abs(wrap_pi(est.yaw_rad - e.yaw_rad)), deg_to_rad(0.2));
}

}  // namespace
}  // namespace inswb::align

namespace inswb::align {
namespace {

TEST(Fine, SigmaIsHonestUnderTheSimulatorsFullBandFlickerWithThe2Point5BPrior) {
  // The flicker of the simulator (band to 1e6 s) leaves each run's bias about 1.75 B off zero and
  // wandering; with no turn-on bias at all, the prior align::fine_model builds from a spec sheet
  // that states B and no repeatability (2.5 B, docs/alignment.md) must make the heading σ honest. 16 runs: the RMS of
  // N(0, 1) values lies in [0.57, 1.46] with 99 % probability (χ²₁₆); a prior of B gave 2.2.
  double z2 = 0.0;
  const int runs = 16;
  for (int i = 0; i < runs; ++i) {
    det::Rng rng(500 + i);
    const double yaw = deg_to_rad(360.0 * rng.uniform());
    SimulationConfig c = session({0.02, -0.01, yaw}, 23.0, 300.0, 200.0);
    c.seed = 900 + i;
    c.gyro_noise.white = kArw;
    c.gyro_noise.bias_instability = kGyroBias;
    c.accel_noise.white = kVrw;
    c.accel_noise.bias_instability = kAccelBias;
    NoiseDescription known;  // what the spec sheet says: white noise and B, no turn-on repeatability
    known.profile = DeviceProfile{};
    known.profile->spec.gyro_arw = kArw;
    known.profile->spec.gyro_bias_instability = kGyroBias;
    known.profile->spec.accel_vrw = kVrw;
    known.profile->spec.accel_bias_instability = kAccelBias;
    const SourcedFineModel m = fine_model(known);
    ASSERT_EQ(m.gyro_bias_source, "bias instability (2.5 B)");
    const AlignmentResult r = align_static(simulate(c).log, site_reference(site_of(23.0)), m.model, fast_options());
    z2 += std::pow(wrap_pi(r.fine.euler_nb.yaw_rad - yaw) / r.fine.euler_sigma_rad.z(), 2);
  }
  const double z_rms = std::sqrt(z2 / runs);
  RecordProperty("z_rms_yaw_flicker", std::to_string(z_rms));
  EXPECT_GT(z_rms, 0.57);
  EXPECT_LT(z_rms, 1.46);
}

}  // namespace
}  // namespace inswb::align
