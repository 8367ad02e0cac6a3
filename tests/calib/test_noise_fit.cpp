// Noise terms recovered from simulated logs of known truth, and the honesty of their bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"

namespace inswb::calib {
namespace {

using testsupport::ScenarioBuilder;
using units::deg_h_to_rad_s;
using units::deg_rth_to_rad_s_rthz;

struct Truth {
  double N, B, K;
};

SimulationConfig gyro_log(const Truth& t, double duration_s, double rate_hz, std::uint64_t seed) {
  SimulationConfig c = ScenarioBuilder()
                           .at_rate_hz(rate_hz)
                           .static_for_s(duration_s)
                           .at_site_deg(23.0)
                           .gyro_white(t.N)
                           .gyro_bias_instability(t.B)
                           .gyro_random_walk(t.K)
                           .seed(seed)
                           .config();
  c.gyro_noise.flicker_tau_max_s = 1e5;
  return c;
}

AllanResult characterize(const ImuLog& log) {
  AllanOptions o;
  return characterize_noise(log, o);
}

TEST(NoiseFit, WhiteNoiseAloneGivesNAndFlagsTheRest) {
  const double N = deg_rth_to_rad_s_rthz(0.007);
  const auto sim = simulate(gyro_log({N, 0.0, 0.0}, 3600.0, 100.0, 3));
  ImuLog log = sim.log;
  for (int c = 1; c < 6; ++c) log.channel[c].clear();
  const AllanResult r = characterize(log);
  ASSERT_EQ(r.axes.size(), 1u);
  const auto& w = r.axes[0].fit.terms[kWhite];
  EXPECT_TRUE(w.identifiable);
  EXPECT_NEAR(w.value / N, 1.0, 3.0 * (w.hi - w.lo) / 2.0 / N);  // within 3σ of its own bounds
  EXPECT_LT(std::abs(w.value / N - 1.0), 0.02);                  // and within 2 %: 360 000 samples
  EXPECT_FALSE(r.axes[0].fit.terms[kRateRamp].identifiable);
  EXPECT_FALSE(r.axes[0].fit.terms[kRateRamp].note.empty());
  ASSERT_TRUE(r.axes[0].read_offs.white.has_value());
  EXPECT_NEAR(*r.axes[0].read_offs.white / N, 1.0, 0.03);  // IEEE read-off on the −½ line at 1 s
}

TEST(NoiseFit, PointBoundsCoverTheTruthAcrossSeeds) {
  // The 68 % bounds of single deviations (Greenhall EDF, χ²): across seeds, at fixed τ, the
  // truth N/√τ lies inside about 68 % of the time (40 runs: ±3σ band [0.45, 0.90]).
  const double N = 1e-3;
  const std::size_t taus[] = {1, 32, 1024};  // τ0, mid, long (τ0 = 0.1 s); octave grid
  int inside[3] = {};
  const int runs = 40;
  for (int s = 0; s < runs; ++s) {
    ImuLog log = simulate(gyro_log({N, 0.0, 0.0}, 2000.0, 10.0, 500 + s)).log;
    for (int c = 1; c < 6; ++c) log.channel[c].clear();
    AllanOptions o;
    o.grid.grid = TauGrid::kOctave;
    const auto r = characterize_noise(log, o);
    for (int i = 0; i < 3; ++i) {
      const auto& p = r.axes[0].points[i == 0 ? 0 : i == 1 ? 5 : 10];
      ASSERT_EQ(p.m, taus[i]);
      inside[i] += p.lo <= N / std::sqrt(p.tau_s) && N / std::sqrt(p.tau_s) <= p.hi;
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(inside[i] / double(runs), 0.45) << "m " << taus[i];
    EXPECT_LE(inside[i] / double(runs), 0.90) << "m " << taus[i];
  }
}

TEST(NoiseFit, Imu500RecoversArwBiasInstabilityAndRandomWalk) {
  // Paper Table 1: ARW 0.007 °/√h, bias instability 0.3 °/h; with a rate random walk of
  // 1 °/h/√h, which overtakes the flicker floor at 3·0.44 B²/K² ≈ 430 s, so that a 10 h log
  // shows it over 1.5 decades.
  const Truth t{deg_rth_to_rad_s_rthz(0.007), deg_h_to_rad_s(0.3), units::deg_h_rth_to_rad_s2_rthz(1.0)};
  const auto sim = simulate(gyro_log(t, 10.0 * 3600.0, 10.0, 11));
  ImuLog log = sim.log;
  for (int c = 1; c < 6; ++c) log.channel[c].clear();
  const AllanResult r = characterize(log);
  const auto& f = r.axes[0].fit;
  const double truth[] = {0.0, t.N, t.B, t.K};
  for (Term term : {kWhite, kBiasInstability, kRandomWalk}) {
    const auto& e = f.terms[term];
    EXPECT_TRUE(e.identifiable) << term_name(term) << " " << e.note;
    const double sigma = 0.5 * (e.hi - e.lo);
    EXPECT_NEAR(e.value, truth[term], 3.0 * sigma)
        << term_name(term) << " value " << e.value << " truth " << truth[term];
  }
}

// The correlation span and the model-accuracy floor of noise_fit.cpp were calibrated on the
// gyro mix below (white + flicker + rate random walk); the accelerometer mix validates them on a
// different rate, duration and set of terms.
TEST(NoiseFit, BoundsAreHonestOverSeededRuns) {
  // The truth must fall inside the reported 68 % bounds about 68 % of the time. 40 seeds;
  // a binomial fraction of 40 has σ = 0.074, so [0.45, 0.90] is a ±3σ band around 0.68.
  const Truth t{deg_rth_to_rad_s_rthz(0.007), deg_h_to_rad_s(0.3), units::deg_h_rth_to_rad_s2_rthz(0.5)};
  const int runs = 40;
  int inside[kTermCount] = {};
  for (int s = 0; s < runs; ++s) {
    const auto sim = simulate(gyro_log(t, 4.0 * 3600.0, 10.0, 1000 + s));
    ImuLog log = sim.log;
    for (int c = 1; c < 6; ++c) log.channel[c].clear();
    const NoiseFit f = characterize(log).axes[0].fit;  // a copy: the result is a temporary
    inside[kWhite] += f.terms[kWhite].lo <= t.N && t.N <= f.terms[kWhite].hi;
    inside[kBiasInstability] += f.terms[kBiasInstability].lo <= t.B && t.B <= f.terms[kBiasInstability].hi;
    inside[kRandomWalk] += f.terms[kRandomWalk].lo <= t.K && t.K <= f.terms[kRandomWalk].hi;
  }
  for (Term term : {kWhite, kBiasInstability, kRandomWalk}) {
    const double coverage = static_cast<double>(inside[term]) / runs;
    RecordProperty(std::string("coverage_") + term_name(term), std::to_string(coverage));
    EXPECT_GE(coverage, 0.45) << term_name(term);
    EXPECT_LE(coverage, 0.90) << term_name(term);
  }
}

TEST(NoiseFit, BoundsStayHonestOnAnAccelerometerMix) {
  // IMU500 accelerometer (paper Table 1): VRW 0.0288 (m/s)/√h, bias instability 20 µg; 100 Hz, 1 h.
  const double N = units::mps_rth_to_mps2_rthz(0.0288), B = units::ug_to_mps2(20.0);
  const int runs = 40;
  int inside_n = 0, inside_b = 0;
  for (int s = 0; s < runs; ++s) {
    SimulationConfig c;
    c.rate_hz = 100.0;
    c.duration_s = 3600.0;
    c.accel_noise.white = N;
    c.accel_noise.bias_instability = B;
    c.accel_noise.flicker_tau_max_s = 1e5;
    c.seed = 7000 + s;
    ImuLog log = simulate(c).log;
    for (int ch : {0, 1, 2, 3, 4}) log.channel[ch].clear();
    const NoiseFit f = characterize(log).axes[0].fit;  // a copy: the result is a temporary
    inside_n += f.terms[kWhite].lo <= N && N <= f.terms[kWhite].hi;
    inside_b += f.terms[kBiasInstability].lo <= B && B <= f.terms[kBiasInstability].hi;
  }
  RecordProperty("coverage_vrw", std::to_string(inside_n / double(runs)));
  RecordProperty("coverage_accel_bias_instability", std::to_string(inside_b / double(runs)));
  EXPECT_GE(inside_n / double(runs), 0.45);
  EXPECT_LE(inside_n / double(runs), 0.95);
  EXPECT_GE(inside_b / double(runs), 0.45);
  EXPECT_LE(inside_b / double(runs), 0.90);
}

TEST(Characterize, GapsAreComputedPerStretchAndCombined) {
  const double N = 1e-3;
  auto sim = simulate(gyro_log({N, 0.0, 0.0}, 2000.0, 50.0, 8));
  ImuLog log = sim.log;
  for (int c = 1; c < 6; ++c) log.channel[c].clear();
  // A 30 s hole in the middle, and a constant offset after it that averaging over the gap
  // would turn into a spurious step: 0.02 rad/s, below the 2 deg/s rate shift (5x the windows'
  // noise) that the static/moving test of inspect, which Allan runs too, calls a rotation.
  const std::size_t cut = 50000, hole = 1500;
  log.t_ns.erase(log.t_ns.begin() + cut, log.t_ns.begin() + cut + hole);
  log[Channel::kGx].erase(log[Channel::kGx].begin() + cut, log[Channel::kGx].begin() + cut + hole);
  for (std::size_t k = cut; k < log.size(); ++k) log[Channel::kGx][k] += 0.02;
  const AllanResult r = characterize(log);
  EXPECT_EQ(r.check.stretches.size(), 2u);
  const auto& pts = r.axes[0].points;
  // White noise everywhere: each stretch's own mean is removed, so no step appears.
  for (const auto& p : pts) {
    if (p.tau_s > 200.0) break;
    EXPECT_NEAR(p.dev / (N / std::sqrt(p.tau_s)), 1.0, 5.0 * (p.hi - p.lo) / 2.0 / p.dev) << p.tau_s;
  }
}

TEST(Characterize, WarmUpTransientIsDetected) {
  auto sim = simulate(gyro_log({1e-4, 0.0, 0.0}, 3000.0, 20.0, 9));
  ImuLog log = sim.log;
  for (int c = 1; c < 6; ++c) log.channel[c].clear();
  for (std::size_t k = 0; k < log.size(); ++k)
    log[Channel::kGx][k] += 2e-4 * std::exp(-static_cast<double>(k) / 20.0 / 60.0);
  const AllanResult r = characterize(log);
  ASSERT_TRUE(r.check.warmup_end_s.has_value());
  EXPECT_GT(*r.check.warmup_end_s, 60.0);
  EXPECT_LT(*r.check.warmup_end_s, 600.0);
  const auto clean = simulate(gyro_log({1e-4, 0.0, 0.0}, 3000.0, 20.0, 9));
  ImuLog c = clean.log;
  for (int ch = 1; ch < 6; ++ch) c.channel[ch].clear();
  EXPECT_FALSE(characterize(c).check.warmup_end_s.has_value());
}

TEST(Characterize, TooShortOrUnresolvableIsRefusedWithARecordingLength) {
  auto sim = simulate(gyro_log({1e-4, 0.0, 0.0}, 0.2, 100.0, 1));
  EXPECT_THROW(characterize(sim.log), InsufficientDataError);
  // B overtakes white noise at τ ≈ N²/(0.44 B²) = 4.5 s: a 10 s log (τ ≤ 3.3 s) cannot see it.
  const auto medium = simulate(gyro_log({deg_rth_to_rad_s_rthz(0.007), deg_h_to_rad_s(0.3), 0.0}, 10.0, 100.0, 2));
  ImuLog log = medium.log;
  for (int c = 1; c < 6; ++c) log.channel[c].clear();
  AllanOptions o;
  o.required = {kBiasInstability};
  try {
    characterize_noise(log, o);
    FAIL() << "a 10 s log cannot resolve a 0.3 deg/h bias instability under 0.007 deg/rt-h";
  } catch (const InsufficientDataError& e) {
    EXPECT_NE(std::string(e.what()).find("record at least"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

ImuLog one_gyro_axis(SimulationConfig c) {
  ImuLog log = simulate(c).log;
  for (int ch = 1; ch < 6; ++ch) log.channel[ch].clear();
  return log;
}

TEST(Characterize, AStuckChannelIsReportedAndSkippedAndAllStuckIsRefused) {
  SimulationConfig c = gyro_log({1e-3, 0.0, 0.0}, 200.0, 50.0, 3);
  c.accel_noise.white = 1e-3;
  ImuLog log = simulate(c).log;
  std::fill(log[Channel::kGz].begin(), log[Channel::kGz].end(), 0.0);  // a dead gyro
  std::fill(log[Channel::kAz].begin(), log[Channel::kAz].end(), 1.0);  // an accelerometer stuck at 1.0
  const AllanResult r = characterize(log);
  EXPECT_EQ(r.check.stuck, (std::vector<Channel>{Channel::kGz, Channel::kAz}));
  EXPECT_EQ(r.axes.size(), 4u);
  for (const auto& a : r.axes) EXPECT_TRUE(a.channel != Channel::kGz && a.channel != Channel::kAz);
  for (int c = 0; c < 6; ++c) std::fill(log.channel[c].begin(), log.channel[c].end(), 0.5);
  EXPECT_THROW(characterize(log), InsufficientDataError);
}

TEST(Characterize, ASpectralLineIsNamedOnlyWhenThereIsOne) {
  // White noise plus a 7 Hz sinusoid far above it: the curve has a hump the IEEE model cannot
  // follow, and the periodogram shows the line.
  SimulationConfig c = gyro_log({1e-4, 0.0, 0.0}, 600.0, 100.0, 4);
  c.vibration.fundamental_hz = 7.0;
  c.vibration.gyro_amplitude = Eigen::Vector3d(2e-2, 2e-2, 2e-2);
  const AllanResult r = characterize(one_gyro_axis(c));
  ASSERT_TRUE(r.axes[0].model_rejected) << r.axes[0].fit.reduced_chi2;
  ASSERT_TRUE(r.axes[0].spectral_line_hz.has_value());
  EXPECT_NEAR(*r.axes[0].spectral_line_hz, 7.0, 100.0 / 1024.0);  // one bin of the 1024-point periodogram
  // A warm-up drift rejects the model too, but is no spectral line.
  ImuLog warm = one_gyro_axis(gyro_log({1e-4, 0.0, 0.0}, 3000.0, 20.0, 9));
  for (std::size_t k = 0; k < warm.size(); ++k)
    warm[Channel::kGx][k] += 5e-4 * std::exp(-static_cast<double>(k) / 20.0 / 300.0);
  const AllanResult w = characterize(warm);
  EXPECT_FALSE(w.axes[0].spectral_line_hz.has_value());
}

TEST(SpecCheck, ALimitInsideTheBoundsIsMarginalAndTheVerdictsFollowTheBounds) {
  const double N = deg_rth_to_rad_s_rthz(0.01);
  const AllanResult r = characterize(one_gyro_axis(gyro_log({N, 0.0, 0.0}, 2000.0, 50.0, 12)));
  const TermEstimate& w = r.axes[0].fit.terms[kWhite];
  ASSERT_TRUE(w.identifiable);
  NoiseSpec spec;
  spec.gyro_arw = 0.5 * (w.lo + w.hi);  // inside the bounds
  EXPECT_EQ(spec_check(r, spec).at(0).verdict, SpecVerdict::kMarginal);
  spec.gyro_arw = 1.01 * w.hi;
  EXPECT_EQ(spec_check(r, spec).at(0).verdict, SpecVerdict::kPass);
  spec.gyro_arw = 0.99 * w.lo;
  EXPECT_EQ(spec_check(r, spec).at(0).verdict, SpecVerdict::kFail);
  // An unresolved term (no B in this log) only has an upper bound: below the limit it passes,
  // above it it is marginal, never a FAIL.
  const TermEstimate& b = r.axes[0].fit.terms[kBiasInstability];
  ASSERT_FALSE(b.identifiable);
  spec.gyro_bias_instability = 0.5 * b.hi;
  const auto lines = spec_check(r, spec);
  EXPECT_EQ(lines.at(1).verdict, SpecVerdict::kMarginal);
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

TEST(FilterNoise, TheLargestAxisOfEachTriadAndBoundsForWhatTheLogCouldNotResolve) {
  AllanResult r;
  for (const Channel c : {Channel::kGx, Channel::kGy, Channel::kAz}) {
    AxisResult a;
    a.channel = c;
    r.axes.push_back(a);
  }
  r.axes[0].fit.terms[kWhite] = {1e-5, 0.9e-5, 1.1e-5, true, ""};
  r.axes[1].fit.terms[kWhite] = {0.0, 0.0, 3e-5, false, ""};  // unresolved: its bound leads
  r.axes[0].fit.terms[kRandomWalk] = {2e-7, 1e-7, 3e-7, true, ""};
  r.axes[2].fit.terms[kWhite] = {4e-4, 3.9e-4, 4.1e-4, true, ""};
  const FilterNoise n = filter_noise(r);
  EXPECT_TRUE(n.gyro.present);
  EXPECT_DOUBLE_EQ(n.gyro.white, 3e-5);
  EXPECT_TRUE(n.gyro.white_bounded);
  EXPECT_DOUBLE_EQ(n.gyro.random_walk, 2e-7);
  EXPECT_TRUE(n.gyro.random_walk_bounded) << "gy's random walk is not resolved (hi 0 here)";
  EXPECT_DOUBLE_EQ(n.accel.white, 4e-4);
  // A rejected model gives way to the curve's read-offs where they lead (the PSINS base's sway
  // read 0.19 deg/rt-h off the slope against a fit of 0.085).
  r.axes[0].model_rejected = true;
  r.axes[0].read_offs.white = 5e-5;
  r.axes[0].read_offs.random_walk = 1e-7;  // below the fit's: the fit stays
  const FilterNoise rejected = filter_noise(r);
  EXPECT_DOUBLE_EQ(rejected.gyro.white, 5e-5);
  EXPECT_DOUBLE_EQ(rejected.gyro.random_walk, 2e-7);
  SpecLine s;
  s.measured = 0.8;
  s.limit = 1.0;
  EXPECT_DOUBLE_EQ(s.margin(), 0.25);
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

TEST(CharacterizeNoise, OnlyTheChannelsAskedForAreAnalysed) {
  const SimulationConfig c =
      ScenarioBuilder().at_rate_hz(100.0).static_for_s(120.0).gyro_white(1e-4).accel_white(1e-3).config();
  const ImuLog log = simulate(c).log;
  AllanOptions o;
  o.channels = {false, false, true, true, false, false};
  const AllanResult r = characterize_noise(log, o);
  ASSERT_EQ(r.axes.size(), 2u);
  EXPECT_EQ(r.axes[0].channel, Channel::kGz);
  EXPECT_EQ(r.axes[1].channel, Channel::kAx);
  o.channels.fill(false);
  EXPECT_THROW(characterize_noise(log, o), InputError);
  o.channels.fill(true);
  o.threads = 0;
  ASSERT_TRUE(validate(o));
  EXPECT_EQ(validate(o)->option, "threads");
}

}  // namespace
}  // namespace inswb::calib

#include <inswb/calib/repeatability.hpp>
#include <inswb/devices/det_math.hpp>

namespace inswb::calib {
namespace {

TEST(Repeatability, HandCaseAndOneSessionIsNotDetermined) {
  // Values 1, 2, 3: mean 2, s = 1; no measurement σ.
  const Repeatability r = repeatability({1.0, 2.0, 3.0}, {});
  EXPECT_DOUBLE_EQ(r.mean, 2.0);
  EXPECT_DOUBLE_EQ(r.std, 1.0);
  EXPECT_DOUBLE_EQ(r.value, 1.0);
  // χ²(2) quantiles at 0.1587 and 0.8413: 0.3453 and 3.6833 → s·√(2/3.6833) = 0.737, s·√(2/0.3453) = 2.407.
  EXPECT_NEAR(r.lo, 0.7369, 2e-3);
  EXPECT_NEAR(r.hi, 2.4068, 5e-3);
  // Measurement noise of 0.6 each: √(1 − 0.36) = 0.8.
  EXPECT_NEAR(repeatability({1.0, 2.0, 3.0}, {0.6, 0.6, 0.6}).value, 0.8, 1e-12);
  const Repeatability one = repeatability({5.0}, {0.1});
  EXPECT_FALSE(one.determined);
  EXPECT_NE(one.note.find("two or more"), std::string::npos);
}

TEST(Repeatability, BoundsCoverTheTrueSpreadTwoThirdsOfTheTime) {
  // 2000 units of 8 sessions each: turn-on spread τ = 1, measurement σ = 0.5. The 68 % bounds
  // must hold τ in 68 % of them: binomial σ of the rate over 2000 is 1 %, so [0.64, 0.72] is 4σ.
  det::Rng rng(77);
  int covered = 0;
  const int units = 2000;
  for (int u = 0; u < units; ++u) {
    std::vector<double> v, s(8, 0.5);
    for (int k = 0; k < 8; ++k) v.push_back(rng.gaussian() * 1.0 + rng.gaussian() * 0.5);
    const Repeatability r = repeatability(v, s);
    covered += r.lo <= 1.0 && 1.0 <= r.hi;
  }
  const double rate = static_cast<double>(covered) / units;
  EXPECT_GT(rate, 0.64);
  EXPECT_LT(rate, 0.72);
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

// One log at each level: the estimates are the same, only the bounds move.
std::vector<AllanResult> at_each_level(const ImuLog& log) {
  std::vector<AllanResult> out;
  for (const double level : kConfidenceLevels) {
    AllanOptions o;
    o.confidence = level;
    out.push_back(characterize_noise(log, o));
    EXPECT_EQ(out.back().confidence, level);
  }
  return out;
}

TEST(ConfidenceLevel, EveryBoundWidensFrom68To90To95To99AndNothingElseMoves) {
  const Truth t{deg_rth_to_rad_s_rthz(0.01), deg_h_to_rad_s(1.0), 0.0};
  const std::vector<AllanResult> r = at_each_level(one_gyro_axis(gyro_log(t, 3000.0, 20.0, 21)));
  for (std::size_t k = 1; k < r.size(); ++k) {
    const AxisResult &wide = r[k].axes[0], &narrow = r[k - 1].axes[0];
    ASSERT_EQ(wide.points.size(), narrow.points.size());
    for (std::size_t i = 0; i < wide.points.size(); ++i) {
      const AllanPoint &p = wide.points[i], &q = narrow.points[i];
      EXPECT_EQ(p.dev, q.dev);
      EXPECT_EQ(p.edf, q.edf);
      EXPECT_LT(p.lo, q.lo) << "tau " << p.tau_s << " level " << r[k].confidence;
      EXPECT_GT(p.hi, q.hi) << "tau " << p.tau_s << " level " << r[k].confidence;
    }
    for (int j = 0; j < kTermCount; ++j) {
      const TermEstimate &a = wide.fit.terms[j], &b = narrow.fit.terms[j];
      EXPECT_EQ(a.value, b.value) << term_name(static_cast<Term>(j));
      EXPECT_EQ(a.identifiable, b.identifiable) << "model selection keeps its own 1 sigma rule";
      EXPECT_LE(a.lo, b.lo) << term_name(static_cast<Term>(j));  // both may be 0: clamped
      if (b.hi > b.value) {
        EXPECT_GT(a.hi, b.hi) << term_name(static_cast<Term>(j));
      }
    }
  }
  // The white term's upper bound is the squared coefficient + z σ: its excess over the value
  // grows as z, 1 : 1.645 : 1.960 : 2.576 to first order in σ/p (a few % here).
  const TermEstimate& w68 = r[0].axes[0].fit.terms[kWhite];
  ASSERT_TRUE(w68.identifiable);
  const double p = w68.value * w68.value, sd = w68.hi * w68.hi - p;
  ASSERT_LT(sd / p, 0.1);
  for (std::size_t k = 1; k < r.size(); ++k) {
    const double z = two_sided_z(r[k].confidence);
    EXPECT_NEAR(r[k].axes[0].fit.terms[kWhite].hi, std::sqrt(p + z * sd), 1e-12 * w68.hi) << r[k].confidence;
  }
}

TEST(ConfidenceLevel, ATermJustUnderTheLimitPassesAt68AndIsMarginalAt95) {
  // ARW 0.01 deg/rt-h measured on a 2000 s log, the limit 1.5 of its 1σ above the value: inside the
  // 68 % upper bound (z = 1), short of the 90, 95 and 99 % ones (z = 1.64, 1.96, 2.58). The same
  // distance below the value: FAIL at 68 %, MARGINAL at 95 %.
  const double N = deg_rth_to_rad_s_rthz(0.01);
  const std::vector<AllanResult> r = at_each_level(one_gyro_axis(gyro_log({N, 0.0, 0.0}, 2000.0, 50.0, 12)));
  const TermEstimate& w = r[0].axes[0].fit.terms[kWhite];
  ASSERT_TRUE(w.identifiable);
  ASSERT_LT((w.hi - w.value) / w.value, 0.05);  // the first-order regime of p ± z σ
  NoiseSpec spec;
  spec.gyro_arw = w.value + 1.5 * (w.hi - w.value);
  const SpecVerdict want_above[] = {SpecVerdict::kPass, SpecVerdict::kMarginal, SpecVerdict::kMarginal,
                                    SpecVerdict::kMarginal};
  for (std::size_t k = 0; k < r.size(); ++k) {
    const SpecLine l = spec_check(r[k], spec).at(0);
    EXPECT_EQ(l.verdict, want_above[k]) << "level " << r[k].confidence << ": [" << l.lo << ", " << l.measured_hi
                                        << "], limit " << l.limit;
    EXPECT_EQ(l.confidence, r[k].confidence);
    EXPECT_EQ(l.measured, w.value);
  }
  spec.gyro_arw = w.value - 1.5 * (w.value - w.lo);
  EXPECT_EQ(spec_check(r[0], spec).at(0).verdict, SpecVerdict::kFail);
  EXPECT_EQ(spec_check(r[2], spec).at(0).verdict, SpecVerdict::kMarginal);
}

TEST(ConfidenceLevel, OnlyTheFourLevelsAreTaken) {
  AllanOptions o;
  EXPECT_EQ(o.confidence, kOneSigma);
  EXPECT_FALSE(validate(o));
  o.confidence = 0.68;  // the word, not the level: the CLI maps it (confidence_level)
  ASSERT_TRUE(validate(o));
  EXPECT_EQ(validate(o)->option, "confidence");
  const ImuLog log = one_gyro_axis(gyro_log({1e-3, 0.0, 0.0}, 200.0, 50.0, 3));
  EXPECT_THROW(characterize_noise(log, o), std::invalid_argument);
}

}  // namespace
}  // namespace inswb::calib
