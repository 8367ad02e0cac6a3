// The simulator against physics: gravity and Earth-rate projections, turn angles, noise ADEV.
#include <gtest/gtest.h>

#include <inswb/devices/frames.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <numeric>

#include "allan_reference.hpp"

namespace inswb {
namespace {

using units::deg_to_rad;

SimulationConfig static_config(double lat_deg, const EulerZyx& att, double duration_s, double rate_hz) {
  SimulationConfig c;
  c.rate_hz = rate_hz;
  c.site = {deg_to_rad(lat_deg), deg_to_rad(120.0), 50.0};
  c.motion.C_b_n0 = C_b_n_from_euler(att);
  c.duration_s = duration_s;
  return c;
}

Eigen::Vector3d mean_triad(const ImuLog& log, int first, std::size_t b = 0, std::size_t e = 0) {
  if (e == 0) e = log.size();
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a)
    m[a] = std::accumulate(log.channel[first + a].begin() + b, log.channel[first + a].begin() + e, 0.0) / double(e - b);
  return m;
}

TEST(Simulator, LevelNorthFacingSensesMinusGAndEarthRate) {
  // Hand-computed: level, yaw 0 at 23° N: f = (0, 0, −g), ω = Ω (cos L, 0, −sin L).
  const auto sim = simulate(static_config(23.0, {}, 2.0, 100.0));
  const double g = sim.truth.reference.g_mps2, W = 7.292115e-5, L = deg_to_rad(23.0);
  const ImuSample s = sim.log.sample(10);
  EXPECT_NEAR(s.accel.z(), -g, 1e-12);
  // Above the ellipsoid normal gravity tilts slightly north (GeographicLib gammay, 3e-7 m/s² at
  // 50 m, 23° N): a level IMU senses its negative on x.
  EXPECT_NEAR(s.accel.x(), -sim.truth.reference.g_n.x(), 1e-15);
  EXPECT_LT(std::abs(s.accel.x()), 1e-6);
  EXPECT_NEAR(s.gyro.x(), W * std::cos(L), 1e-17);
  EXPECT_NEAR(s.gyro.z(), -W * std::sin(L), 1e-17);
}

TEST(Simulator, NoseEastSeesEarthRateOnMinusY) {
  // Yaw 90°: body x east, body y south, so ω_b = (0, −Ω cos L, −Ω sin L).
  const auto sim = simulate(static_config(45.0, {0, 0, deg_to_rad(90)}, 1.0, 100.0));
  const double W = 7.292115e-5, L = deg_to_rad(45.0);
  const ImuSample s = sim.log.sample(3);
  EXPECT_NEAR(s.gyro.x(), 0.0, 1e-18);
  EXPECT_NEAR(s.gyro.y(), -W * std::cos(L), 1e-18);
  EXPECT_NEAR(s.gyro.z(), -W * std::sin(L), 1e-18);
}

TEST(Simulator, TiltedMeanEqualsGravityAndEarthRateProjections) {
  const EulerZyx att{deg_to_rad(-35.0), deg_to_rad(20.0), deg_to_rad(-170.0)};
  SimulationConfig c = static_config(-33.9, att, 60.0, 200.0);
  c.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.007);
  c.accel_noise.white = units::mps_rth_to_mps2_rthz(0.0288);
  const auto sim = simulate(c);
  const Eigen::Matrix3d C = C_b_n_from_euler(att);
  const Eigen::Vector3d f_expected = static_f_ib_b(C, sim.truth.reference);
  const Eigen::Vector3d w_expected = static_omega_ib_b(C, sim.truth.reference);
  // Tolerance: 5σ of a mean of white noise, σ_mean = N / √T.
  const double tol_f = 5.0 * c.accel_noise.white / std::sqrt(60.0);
  const double tol_w = 5.0 * c.gyro_noise.white / std::sqrt(60.0);
  const Eigen::Vector3d f_mean = mean_triad(sim.log, 3), w_mean = mean_triad(sim.log, 0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(f_mean[a], f_expected[a], tol_f) << "axis " << a;
    EXPECT_NEAR(w_mean[a], w_expected[a], tol_w) << "axis " << a;
  }
  EXPECT_NEAR(f_expected.norm(), sim.truth.reference.g_mps2, 1e-12);
}

TEST(Simulator, DeterministErrorsFollowTheModel) {
  SimulationConfig c = static_config(23.0, {0.1, -0.2, 1.0}, 1.0, 50.0);
  c.errors.gyro.bias = Eigen::Vector3d(1e-5, -2e-5, 3e-5);
  c.errors.gyro.scale_factor = Eigen::Vector3d(1e-3, 0, -2e-3);
  c.errors.accel.bias = Eigen::Vector3d(0.01, 0.02, -0.03);
  c.errors.accel.misalignment(2, 0) = 1e-3;
  const auto sim = simulate(c);
  const Eigen::Matrix3d C = c.motion.C_b_n0;
  const ImuSample s = sim.log.sample(7);
  EXPECT_LT((s.accel - apply(c.errors.accel, static_f_ib_b(C, sim.truth.reference))).norm(), 1e-12);
  EXPECT_LT((s.gyro - apply(c.errors.gyro, static_omega_ib_b(C, sim.truth.reference))).norm(), 1e-17);
}

TEST(Simulator, CountsOutputIsWholeCountsOfTheNominalScale) {
  SimulationConfig c = static_config(10.0, {}, 1.0, 100.0);
  c.accel_output = Signal::kCounts;
  c.errors.accel.sensitivity = 2048.0 / units::kStandardGravity;
  c.errors.accel.bias = Eigen::Vector3d(12, -7, 3);
  const auto sim = simulate(c);
  const double az = sim.log[Channel::kAz][5];
  EXPECT_EQ(az, std::round(az));
  EXPECT_NEAR(az, -sim.truth.reference.g_mps2 * c.errors.accel.sensitivity + 3, 0.5);
  EXPECT_EQ(sim.log.accel_signal, Signal::kCounts);
}

TEST(Simulator, SpinIntegratesToItsAngle) {
  // Level IMU, two turns about the vertical (n z, down) at 100°/s with 200°/s² ramps: the body z
  // gyro integrates to +720° plus the Earth rate's vertical part over the whole log.
  SimulationConfig c = static_config(40.0, {}, 0.0, 400.0);
  MotionSegment hold;
  hold.duration_s = 1.0;
  MotionSegment turn;
  turn.kind = MotionSegment::Kind::kRotate;
  turn.axis_n = Eigen::Vector3d::UnitZ();
  turn.angle_rad = deg_to_rad(720.0);
  turn.rate_rad_s = deg_to_rad(100.0);
  turn.accel_rad_s2 = deg_to_rad(200.0);
  c.motion.segments = {hold, turn, hold};
  c.gyro_output = Signal::kIncrement;
  const auto sim = simulate(c);
  const double T = sim.truth.segments.back().t_end_s;
  EXPECT_NEAR(T, 1.0 + (720.0 / 100.0 + 100.0 / 200.0) + 1.0, 1e-12);  // ramp costs rate/accel
  double sum_z = 0.0;
  for (double v : sim.log[Channel::kGz]) sum_z += v;
  const double earth_z = -7.292115e-5 * std::sin(deg_to_rad(40.0)) * (double(sim.log.size()) / 400.0);
  EXPECT_NEAR(sum_z, deg_to_rad(720.0) + earth_z, 1e-11);
  // After a whole number of turns the attitude is back where it started.
  EXPECT_LT((sim.truth.segments.back().C_b_n_end - c.motion.C_b_n0).norm(), 1e-12);
}

TEST(Simulator, RatesAreIncrementsOverTheInterval) {
  SimulationConfig c = static_config(30.0, {}, 0.0, 200.0);
  MotionSegment spin;
  spin.kind = MotionSegment::Kind::kSpin;
  spin.axis_n = Eigen::Vector3d(1, 1, 0).normalized();
  spin.rate_rad_s = deg_to_rad(-50.0);
  spin.duration_s = 2.0;
  spin.accel_rad_s2 = deg_to_rad(500.0);
  c.motion.segments = {spin};
  c.gyro_noise.white = 1e-4;
  const auto rates = simulate(c);
  c.gyro_output = c.accel_output = Signal::kIncrement;
  const auto incs = simulate(c);
  for (std::size_t k = 0; k < rates.log.size(); k += 37) {
    for (int ch = 0; ch < kChannelCount; ++ch)
      EXPECT_NEAR(incs.log.channel[ch][k], rates.log.channel[ch][k] / 200.0, 1e-15);
  }
}

TEST(Simulator, WhiteNoiseAdevIsNOverRootTau) {
  SimulationConfig c = static_config(0.0, {}, 400.0, 100.0);
  const double N = 1e-3;
  c.gyro_noise.white = N;
  c.seed = 2024;
  const auto sim = simulate(c);
  const auto& y = sim.log[Channel::kGy];
  for (std::size_t m : {1u, 10u, 100u, 1000u}) {
    const double tau = m / 100.0;
    const double expected = N / std::sqrt(tau);
    // Relative 1σ of an overlapping ADEV of white FM is below 1/√(K−1), K = N/m clusters; 4σ.
    const double K = double(y.size()) / double(m);
    EXPECT_NEAR(testsupport::overlapping_adev(y, m) / expected, 1.0, 4.0 / std::sqrt(K - 1)) << "tau " << tau;
  }
}

TEST(Simulator, RandomWalkAndQuantizationAdev) {
  SimulationConfig c = static_config(0.0, {}, 2000.0, 50.0);
  const double K = 1e-5, Q = 2e-6;
  c.accel_noise.random_walk = K;
  c.gyro_noise.quantization = Q;
  // Quantization error is white only with dither: white noise of one step per sample gives
  // N²/τ0 = 12 Q²/τ0², so σ²(τ0) = 12 Q²/τ0² + 3 Q²/τ0² (IEEE 952, C.2) = 15 Q²/τ0².
  c.gyro_noise.white = Q * std::sqrt(12.0) * std::sqrt(50.0);
  c.gyro_output = Signal::kIncrement;
  c.seed = 77;
  const auto sim = simulate(c);
  const auto rates = to_rates(sim.log);
  // 100000 samples: the relative 1σ of σ(τ0) is about 1/√(2·100000) = 0.2 %; allow 1.5 %.
  EXPECT_NEAR(testsupport::overlapping_adev(rates[Channel::kGx], 1) / (std::sqrt(15.0) * Q * 50.0), 1.0, 0.015);
  // Rate random walk: σ(τ) = K √(τ/3) at long τ; 5 clusters only, so the bound is loose (50 %).
  const double tau = 200.0;
  EXPECT_NEAR(testsupport::overlapping_adev(sim.log[Channel::kAx], 10000) / (K * std::sqrt(tau / 3.0)), 1.0, 0.5);
}

TEST(Simulator, FlickerFloorIsPoint664B) {
  // Bias instability: flat ADEV floor (2 ln 2 / π)^½ B = 0.664 B inside the flicker band.
  const double B = 1e-4;
  double ratio_sum = 0.0;
  int count = 0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SimulationConfig c = static_config(0.0, {}, 4000.0, 20.0);
    c.accel_noise.bias_instability = B;
    c.accel_noise.flicker_tau_min_s = 0.1;
    c.accel_noise.flicker_tau_max_s = 1e4;
    c.seed = seed;
    const auto sim = simulate(c);
    for (std::size_t m : {20u, 200u}) {  // τ = 1 s and 10 s
      ratio_sum += testsupport::overlapping_adev(sim.log[Channel::kAz], m) / (0.6643 * B);
      ++count;
    }
  }
  // Eight estimates with roughly 10 % scatter each: their mean lies within 10 % of 1.
  EXPECT_NEAR(ratio_sum / count, 1.0, 0.10);
  RecordProperty("flicker_floor_ratio", std::to_string(ratio_sum / count));
}

TEST(Simulator, OutliersAndVibration) {
  SimulationConfig c = static_config(0.0, {}, 100.0, 100.0);
  c.outliers.probability = 1e-3;
  c.outliers.accel_amplitude = 5.0;
  c.outliers.gyro_amplitude = 0.5;
  c.vibration.fundamental_hz = 12.5;
  c.vibration.accel_amplitude = Eigen::Vector3d(0.0, 0.0, 0.2);
  const auto sim = simulate(c);
  std::size_t total = 0;
  for (auto n : sim.truth.outliers_per_channel) total += n;
  const double expected = 1e-3 * 6 * 10000;
  EXPECT_NEAR(double(total), expected, 5.0 * std::sqrt(expected));
  // Away from spikes, az oscillates with amplitude 0.2 about −g: its RMS is 0.2/√2.
  double sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < sim.log.size(); ++k) {
    const double d = sim.log[Channel::kAz][k] + sim.truth.reference.g_mps2;
    if (std::abs(d) < 1.0) {
      sum2 += d * d;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2 / std::sqrt(2.0), 0.005);
}

TEST(Simulator, SameSeedSameBits) {
  SimulationConfig c = static_config(23.0, {}, 20.0, 600.0);
  c.gyro_noise.white = 1e-5;
  c.gyro_noise.bias_instability = 1e-6;
  c.accel_noise.white = 1e-3;
  c.vibration.fundamental_hz = 25;
  c.vibration.gyro_amplitude = Eigen::Vector3d(1e-3, 1e-3, 1e-3);
  const auto a = simulate(c), b = simulate(c);
  for (int ch = 0; ch < kChannelCount; ++ch) EXPECT_EQ(a.log.channel[ch], b.log.channel[ch]);
  EXPECT_EQ(a.log.t_ns, b.log.t_ns);
  c.seed = 2;
  EXPECT_NE(simulate(c).log.channel[0], a.log.channel[0]);
  // Timestamps at 600 Hz are exact: sample k at (k+1)/600 s.
  EXPECT_EQ(a.log.t_ns[599], 1'000'000'000);
  EXPECT_EQ(a.log.t_ns[0], 1'666'667);
}

TEST(Simulator, RejectsInconsistentConfigs) {
  SimulationConfig c = static_config(0.0, {}, 1.0, 100.0);
  EXPECT_FALSE(validate(c));
  c.gyro_noise.white = -1.0;
  EXPECT_EQ(validate(c)->option, "noise");
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = static_config(0.0, {}, 0.0, 100.0);
  EXPECT_EQ(validate(c)->option, "duration_s");  // no motion, no duration
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = static_config(0.0, {}, 1.0, 100.0);
  c.errors.accel.misalignment(0, 0) = 0.1;
  EXPECT_EQ(validate(c)->option, "errors.misalignment");
  EXPECT_THROW(simulate(c), std::invalid_argument);
}

}  // namespace
}  // namespace inswb

namespace inswb {
namespace {

TEST(Simulator, TurnOnBiasIsOneConstantPerSessionAndLeavesTheOtherStreamsAlone) {
  SimulationConfig c = static_config(0.0, {}, 20.0, 100.0);
  c.gyro_noise.white = 1e-4;
  const Simulation before = simulate(c);
  c.gyro_noise.turn_on = units::deg_h_to_rad_s(10.0);
  const Simulation with = simulate(c);
  for (int a = 0; a < 3; ++a) {
    const double d0 = with.log.channel[a][0] - before.log.channel[a][0];
    EXPECT_NEAR(d0, with.truth.turn_on_gyro[a], 1e-15);  // the same noise, shifted by the drawn constant
    EXPECT_NEAR(with.log.channel[a][1999] - before.log.channel[a][1999], d0, 1e-15);
  }
  EXPECT_EQ(with.log.channel[3], before.log.channel[3]);  // the accelerometers untouched
  // Over seeds the drawn constants scatter with the given σ: 300 draws, the sample σ within 10 %.
  double s2 = 0.0;
  for (int seed = 0; seed < 100; ++seed) {
    c.seed = 1000 + static_cast<std::uint64_t>(seed);
    c.duration_s = 0.05;
    const Simulation s = simulate(c);
    s2 += s.truth.turn_on_gyro.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2 / 300.0) / units::deg_h_to_rad_s(10.0), 1.0, 0.1);
}

}  // namespace
}  // namespace inswb
