// Issue 24: Allan characterization on every grade and rate, and on logs that move.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <string>

#include "reference_data.hpp"
#include "scenario_builder.hpp"
#include "shared_data.hpp"

namespace inswb::calib {
namespace {

using units::deg_h_to_rad_s;
using units::deg_rth_to_rad_s_rthz;

struct Grade {
  const char* name;
  double arw_deg_rth, bias_instability_deg_h;
};
// Typical datasheet figures of each grade (issue 24).
constexpr Grade kGrades[] = {
    {"consumer", 0.3, 10.0}, {"industrial", 0.15, 3.0}, {"tactical", 0.05, 0.5}, {"navigation", 0.002, 0.005}};
constexpr double kRates[] = {1.0, 10.0, 100.0, 400.0, 2000.0};

// How far the truth lies outside a term's bounds, in units of the bound on its side. Measured on
// the squared coefficient, where the fit's errors are Gaussian (a term near zero has lo = 0 in σ).
double excess_sigmas(const TermEstimate& e, double truth) {
  const double p = e.value * e.value, t = truth * truth;
  if (t >= p) return (t - p) / std::max(e.hi * e.hi - p, 1e-300);
  return (p - t) / std::max(p - e.lo * e.lo, 1e-300);
}

// The white (ARW) and bias-instability terms of 4 grades x 5 rates, 2 seeds x 3 gyro axes each
// (the simulator gives every axis of a triad the same noise, independently drawn). A log holds at
// most 2^18 samples (a day at 1 Hz), so that the whole matrix runs in well under a minute. The
// bias instability B overtakes the white noise N at τc = N² / (0.441 B²): 7.4 s (consumer) to
// 1300 s (navigation). A log of T ≥ 100 τc shows its floor over more than a decade (τ up to T/3)
// and must resolve B; one of T ≤ τc (τ ≤ τc/3, where B is at most a quarter of σ²) must leave it
// unresolved, with an upper bound; in between either, but never with bounds the truth contradicts
// (at 32 τc one axis in six found the floor masked; at 1.6 τc one resolved B at 2.3x the truth
// with bounds that hold it).
TEST(AllanGradeRate, NoiseTermsAreHonestOnEveryGradeAndRate) {
  int white_inside = 0, white_runs = 0, b_inside = 0, b_resolved = 0;
  for (const Grade& g : kGrades) {
    const double N = deg_rth_to_rad_s_rthz(g.arw_deg_rth), B = deg_h_to_rad_s(g.bias_instability_deg_h);
    const double tau_c = N * N / (0.4412746 * B * B);
    for (const double rate : kRates) {
      const double duration = std::min(std::pow(2.0, 18), 2.0 * 86400.0 * rate) / rate;
      int cell_white_inside = 0;
      for (int seed = 1; seed <= 2; ++seed) {
        SimulationConfig c;
        c.rate_hz = rate;  // the simulator's rates are interval means: a 1 Hz log is an averaged one
        c.duration_s = duration;
        c.seed = 100 * static_cast<std::uint64_t>(seed) + static_cast<std::uint64_t>(rate);
        c.gyro_noise.white = N;
        c.gyro_noise.bias_instability = B;
        AllanOptions o;
        o.channels = {true, true, true, false, false, false};
        const AllanResult r = characterize_noise(simulate(c).log, o);
        ASSERT_EQ(r.axes.size(), 3u);
        for (const AxisResult& a : r.axes) {
          const std::string where = std::string(g.name) + " " + std::to_string(static_cast<int>(rate)) + " Hz, " +
                                    std::to_string(static_cast<int>(duration)) + " s, seed " + std::to_string(seed) +
                                    " " + axis_name(a.channel);
          const auto& w = a.fit.terms[kWhite];
          const auto& b = a.fit.terms[kBiasInstability];
          EXPECT_TRUE(w.identifiable) << where << ": " << w.note;
          ++white_runs;
          const bool in = w.lo <= N && N <= w.hi;
          white_inside += in;
          cell_white_inside += in;
          if (duration >= 100.0 * tau_c) {
            EXPECT_TRUE(b.identifiable) << where << ": " << b.note;
          }
          if (duration <= tau_c) {
            EXPECT_FALSE(b.identifiable) << where << ": B " << b.value / B << " x truth";
          }
          if (b.identifiable) {
            ++b_resolved;
            b_inside += b.lo <= B && B <= b.hi;
          }
          // No term is reported resolved with bounds that exclude the truth by more than 4σ, and
          // an unresolved term's upper bound holds (the rate random walk, quantization and rate
          // ramp are absent: their truth is 0).
          const double truth[kTermCount] = {0.0, N, B, 0.0, 0.0};
          for (int t = 0; t < kTermCount; ++t) {
            const TermEstimate& e = a.fit.terms[t];
            EXPECT_LE(excess_sigmas(e, truth[t]), 4.0)
                << where << " " << term_name(static_cast<Term>(t)) << (e.identifiable ? " resolved " : " bound ")
                << e.value << " [" << e.lo << ", " << e.hi << "], truth " << truth[t];
          }
        }
      }
      // With honest 68 % bounds, none of six axes inside has a probability of 0.1 %.
      EXPECT_GE(cell_white_inside, 1) << g.name << " " << rate
                                      << " Hz: the white term's bounds missed the truth on every axis";
    }
  }
  const double white = static_cast<double>(white_inside) / white_runs;
  const double bias = static_cast<double>(b_inside) / std::max(1, b_resolved);
  RecordProperty("coverage_white", std::to_string(white));
  RecordProperty("coverage_bias_instability", std::to_string(bias));
  RecordProperty("bias_instability_resolved", std::to_string(b_resolved));
  // 120 white terms: σ of a 68 % fraction is 0.043, so 0.55 is 3σ below it. The white bounds are
  // conservative by design (the 2 % model floor, docs/allan.md), so no upper limit is set on them.
  EXPECT_GE(white, 0.55);
  // B where resolved (about 90 runs, σ 0.05): within ±3σ of 0.68.
  EXPECT_GE(bias, 0.52);
  EXPECT_LE(bias, 0.84);
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

TEST(AllanGradeRate, TheNoiseTypeOfTheBoundsNeverGetsWhiterWithTau) {
  // An industrial-grade gyro at 400 Hz for 22 min: at τ ≥ 40 s the lag-1 ACF of a few dozen
  // averages said white PM after flicker FM, whose EDF (2.5e5) then pinned the fit to a bias
  // instability 26 % low with a 0.7 % σ. The dominant type of a power-law mix only gets redder.
  SimulationConfig c;
  c.rate_hz = 400.0;
  c.duration_s = std::pow(2.0, 19) / c.rate_hz;
  c.seed = 500;
  const double N = units::deg_rth_to_rad_s_rthz(0.15), B = units::deg_h_to_rad_s(3.0);
  c.gyro_noise.white = N;
  c.gyro_noise.bias_instability = B;
  AllanOptions o;
  o.channels = {false, true, false, false, false, false};
  const AllanResult r = characterize_noise(simulate(c).log, o);
  const AxisResult& a = r.axes.at(0);
  for (std::size_t i = 1; i < a.points.size(); ++i)
    EXPECT_LE(a.points[i].alpha, a.points[i - 1].alpha) << a.points[i].tau_s;
  EXPECT_LE(excess_sigmas(a.fit.terms[kBiasInstability], B), 4.0) << a.fit.terms[kBiasInstability].value / B;
  EXPECT_FALSE(a.fit.terms[kRateRamp].identifiable);
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

// A consumer gyro at 100 Hz (ARW 0.3 deg/rt-h, B 10 deg/h), white accelerometers.
SimulationConfig consumer_log(double rate_hz, std::uint64_t seed) {
  return testsupport::ScenarioBuilder()
      .at_rate_hz(rate_hz)
      .seed(seed)
      .at_site_deg(45.0)
      .gyro_arw_deg_rth(0.3)
      .gyro_bias_instability(deg_h_to_rad_s(10.0))
      .accel_vrw_mps_rth(0.05)
      .config();
}

MotionSegment hold(double s) {
  MotionSegment m;
  m.duration_s = s;
  return m;
}

// A turn by hand: `deg` about an n-fixed axis at up to 60 deg/s, 200 deg/s² ramps.
MotionSegment turn(const Eigen::Vector3d& axis_n, double deg) {
  MotionSegment m;
  m.kind = MotionSegment::Kind::kRotate;
  m.axis_n = axis_n;
  m.angle_rad = units::deg_to_rad(deg);
  m.rate_rad_s = units::deg_to_rad(60.0);
  m.accel_rad_s2 = units::deg_to_rad(200.0);
  return m;
}

TEST(AllanMotion, ALogTurnedByHandInTheMiddleIsCharacterizedOverItsRest) {
  // 15 min at rest, then turned by hand about z and tilted about x, five times with 2 to 6 s
  // holds, then 15 min at rest: what a bench log handled in the middle looks like.
  SimulationConfig c = consumer_log(100.0, 21);
  c.motion.segments.push_back(hold(900.0));
  const double holds[] = {2.0, 4.0, 3.0, 6.0, 2.5};
  for (int i = 0; i < 5; ++i) {
    c.motion.segments.push_back(turn(Eigen::Vector3d::UnitZ(), i % 2 ? -120.0 : 90.0));
    c.motion.segments.push_back(hold(holds[i]));
    c.motion.segments.push_back(turn(Eigen::Vector3d::UnitX(), i % 2 ? -30.0 : 45.0));
    c.motion.segments.push_back(hold(holds[i]));
  }
  c.motion.segments.push_back(hold(900.0));
  const Simulation sim = simulate(c);
  const AllanResult r = characterize_noise(sim.log, AllanOptions{});
  ASSERT_TRUE(r.check.motion.checked);
  EXPECT_GE(r.check.motion.moving_stretches, 5u);  // holds of 2 s may merge two turns into one stretch
  EXPECT_LE(r.check.motion.moving_stretches, 10u);
  EXPECT_GE(r.check.stretches.size(), 2u);
  EXPECT_LT(r.check.motion.rest_s, r.check.duration_s - 10.0);  // the turns (≥ 1.6 s each) are out
  EXPECT_GT(r.check.motion.rest_s, 1800.0);
  bool said = false;
  for (const auto& n : r.check.notes) said = said || n.find("motion: the log moves") != std::string::npos;
  EXPECT_TRUE(said);
  // The noise terms of the rest against the truth, on every axis (the turns would put tens of
  // deg/h/rt-h into gyro z's random walk and a hump at 1-10 s into every axis).
  const double N_g = c.gyro_noise.white, B_g = c.gyro_noise.bias_instability, N_a = c.accel_noise.white;
  ASSERT_EQ(r.axes.size(), 6u);
  for (const AxisResult& a : r.axes) {
    const bool gyro = static_cast<int>(a.channel) < 3;
    const double truth[kTermCount] = {0.0, gyro ? N_g : N_a, gyro ? B_g : 0.0, 0.0, 0.0};
    EXPECT_FALSE(a.model_rejected) << axis_name(a.channel) << " chi2 " << a.fit.reduced_chi2;
    EXPECT_TRUE(a.fit.terms[kWhite].identifiable) << axis_name(a.channel);
    for (int t = 0; t < kTermCount; ++t) {
      const TermEstimate& e = a.fit.terms[t];
      EXPECT_LE(excess_sigmas(e, truth[t]), 3.0)
          << axis_name(a.channel) << " " << term_name(static_cast<Term>(t)) << " " << e.value << " [" << e.lo << ", "
          << e.hi << "] truth " << truth[t];
    }
  }
}

TEST(AllanMotion, ALogThatMostlyMovesIsRefusedWithWhatTheAnalysisNeeds) {
  // Two minutes of turning by hand with pauses of half a second: no rest stretch of 201 samples.
  SimulationConfig c = consumer_log(100.0, 22);
  for (int i = 0; i < 30; ++i) {
    c.motion.segments.push_back(turn(Eigen::Vector3d::UnitZ(), i % 2 ? -150.0 : 150.0));
    c.motion.segments.push_back(hold(0.5));
  }
  try {
    characterize_noise(simulate(c).log, AllanOptions{});
    FAIL() << "a log that mostly moves has no rest to characterize";
  } catch (const InsufficientDataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rest is too little for Allan analysis"), std::string::npos) << m;
    EXPECT_NE(m.find("two decades of tau"), std::string::npos) << m;
  }
}

TEST(AllanMotion, AStaticLogAndFrequencyDataAreNotMotion) {
  // A static IMU log: one stretch, the whole log, nothing said about motion.
  SimulationConfig c = consumer_log(100.0, 23);
  c.duration_s = 1800.0;
  const AllanResult r = characterize_noise(simulate(c).log, AllanOptions{});
  EXPECT_TRUE(r.check.motion.checked);
  EXPECT_EQ(r.check.motion.moving_stretches, 0u);
  EXPECT_DOUBLE_EQ(r.check.motion.static_fraction, 1.0);
  ASSERT_EQ(r.check.stretches.size(), 1u);
  EXPECT_EQ(r.check.stretches[0].end, r.check.stretches[0].begin + simulate(c).log.size());
  for (const auto& n : r.check.notes) EXPECT_EQ(n.find("motion"), std::string::npos) << n;
}

TEST(AllanMotion, FrequencyStandardsDataAreNotMotion) {
  // The Stable32 and NIST references are fractional frequency (around 1e-11 for the GPS and OCXO
  // runs, order one for NBS14 and the pink-noise set), analysed as one rate channel: inspect's
  // test calls nothing of them moving (the shift limit is at least 0.5 deg/s; a flicker or random
  // walk of frequency scatters the 1 s windows alike).
  INSWB_SHARED_DATA_OR_SKIP(pink, "allan/pink_frequency.txt");
  for (const char* file : {"allan/pink_frequency.txt", "allan/nbs14_1000pt_freq.txt", "allan/ocxo_frequency_hz.txt"}) {
    std::vector<double> y = testsupport::read_values(testsupport::shared_data_dir() / file);
    if (std::string(file).find("ocxo") != std::string::npos)
      for (double& v : y) v = (v - 1e7) / 1e7;
    ImuLog log;
    for (std::size_t k = 0; k < y.size(); ++k) log.t_ns.push_back(static_cast<std::int64_t>(k) * 1'000'000'000);
    log[Channel::kGx] = y;
    const AllanResult r = characterize_noise(log, AllanOptions{});
    EXPECT_EQ(r.check.motion.moving_stretches, 0u) << file << ": static " << r.check.motion.static_fraction;
    EXPECT_EQ(r.check.stretches.size(), 1u) << file;
  }
}

}  // namespace
}  // namespace inswb::calib
