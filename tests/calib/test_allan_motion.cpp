// Issue 24: Allan characterization on every grade and rate, and on logs that move.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <string>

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
          if (duration >= 100.0 * tau_c) EXPECT_TRUE(b.identifiable) << where << ": " << b.note;
          if (duration <= tau_c) EXPECT_FALSE(b.identifiable) << where << ": B " << b.value / B << " x truth";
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
