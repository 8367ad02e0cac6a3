// Preprocessing against simulated truth: the spikes the simulator injected are found, Gaussian
// noise loses its 3σ tail and no more, and the low-pass keeps means and phases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <inswb/align/preprocess.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <numeric>

#include "scenario_builder.hpp"

namespace inswb::align {
namespace {

using testsupport::ScenarioBuilder;

SimulationConfig static_log(double duration_s, std::uint64_t seed) {
  return ScenarioBuilder()
      .at_rate_hz(200)
      .static_for_s(duration_s)
      .at_site_deg(23.0)
      .gyro_white(1e-3)
      .accel_white(1e-2)
      .seed(seed)
      .config();
}

TEST(Outliers, InjectedSpikesAreFoundAndOnlyTheGaussianTailBesides) {
  SimulationConfig c = static_log(300.0, 3);
  c.outliers.probability = 1e-3;
  c.outliers.gyro_amplitude = 0.5;   // ≈ 7 σ of the per-sample gyro noise (σ = N/√Δt = 0.014 rad/s)
  c.outliers.accel_amplitude = 2.0;  // ≈ 14 σ of the accelerometer noise (0.14 m/s²)
  const Simulation sim = simulate(c);
  ImuLog log = sim.log;
  const OutlierResult r = remove_outliers(log);
  std::size_t found = 0;
  for (std::size_t k : sim.truth.outlier_samples) found += std::binary_search(r.samples.begin(), r.samples.end(), k);
  EXPECT_GE(found, static_cast<std::size_t>(0.98 * static_cast<double>(sim.truth.outlier_samples.size())));
  // Besides the spikes, a 3σ rule removes P(|Z| > 3) = 0.27 % of Gaussian samples per channel.
  const double n = static_cast<double>(log.size());
  for (int ch = 0; ch < kChannelCount; ++ch) {
    const double extra = static_cast<double>(r.removed[ch]) - static_cast<double>(sim.truth.outliers_per_channel[ch]);
    EXPECT_NEAR(extra / n, 0.0027, 5.0 * std::sqrt(0.0027 / n)) << ch;
  }
  // Replaced by interpolation: the sampling stays uniform and every value is finite.
  EXPECT_EQ(log.size(), sim.log.size());
  for (const auto& ch : log.channel)
    for (double v : ch) ASSERT_TRUE(std::isfinite(v));
}

TEST(Outliers, NoiseFreeAndConstantSignalsLoseNothing) {
  const Simulation sim = simulate(ScenarioBuilder().at_rate_hz(100).static_for_s(10).config());
  ImuLog log = sim.log;
  const OutlierResult r = remove_outliers(log);
  EXPECT_TRUE(r.samples.empty());
  EXPECT_EQ(log.channel, sim.log.channel);
}

TEST(SincLowPass, UnitDcGainAttenuationAndZeroPhase) {
  const double rate = 600.0, fc = 5.0;
  const auto h = sinc_lowpass(fc, rate, 601);
  ASSERT_EQ(h.size() % 2, 1u);
  EXPECT_NEAR(std::accumulate(h.begin(), h.end(), 0.0), 1.0, 1e-14);  // a long mean passes unchanged
  for (std::size_t i = 0; i < h.size(); ++i) EXPECT_DOUBLE_EQ(h[i], h[h.size() - 1 - i]);  // symmetric: zero phase
  auto gain = [&](double f) {  // |H(f)| of the symmetric filter
    double re = 0.0;
    const long half = static_cast<long>(h.size() / 2);
    for (long i = -half; i <= half; ++i)
      re += h[static_cast<std::size_t>(i + half)] * std::cos(2.0 * 3.14159265358979 * f / rate * i);
    return std::abs(re);
  };
  EXPECT_NEAR(gain(0.5), 1.0, 1e-3);                // passband
  EXPECT_NEAR(gain(fc), 0.5, 0.05);                 // -6 dB at the cutoff (windowed sinc)
  EXPECT_LT(20.0 * std::log10(gain(25.0)), -60.0);  // engine vibration at 25 Hz: Blackman stop band
  // A 0.5 Hz sinusoid comes through with no delay: its peak stays where it was.
  std::vector<double> y(6000);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = std::sin(2.0 * 3.14159265358979 * 0.5 * k / rate) + 0.3;
  const std::vector<double> x = y;
  filter_zero_phase(y, h);
  for (std::size_t k = 1000; k < 5000; k += 7) EXPECT_NEAR(y[k], x[k], 2e-3) << k;
  EXPECT_THROW(sinc_lowpass(400.0, rate, 31), std::invalid_argument);  // above Nyquist
  std::vector<double> one = {1.0};
  filter_zero_phase(one, h);  // a single sample: nothing to do, and no endless reflection
  EXPECT_EQ(one[0], 1.0);
}

}  // namespace
}  // namespace inswb::align
