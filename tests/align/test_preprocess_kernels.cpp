// The streaming forms of the preprocessing against the plain definitions written out here: the
// FFT overlap-save filter against the direct sum over reflected ends, the sliding-window median
// rule against a median taken afresh for every sample, and the replacement of flagged runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <inswb/align/preprocess.hpp>
#include <random>

namespace inswb::align {
namespace {

// y_k = Σ_t h_t x_{k−half+t}, ends reflected (x_{−j} = x_j, x_{n−1+j} = x_{n−1−j}).
std::vector<double> direct_filter(const std::vector<double>& x, const std::vector<double>& h) {
  const long n = static_cast<long>(x.size()), half = static_cast<long>(h.size() / 2);
  std::vector<double> y(x.size());
  for (long k = 0; k < n; ++k) {
    double s = 0.0;
    for (long t = 0; t < static_cast<long>(h.size()); ++t) {
      long j = k - half + t;
      while (j < 0 || j >= n) j = j < 0 ? -j : 2 * (n - 1) - j;
      s += h[static_cast<std::size_t>(t)] * x[static_cast<std::size_t>(j)];
    }
    y[static_cast<std::size_t>(k)] = s;
  }
  return y;
}

std::vector<double> noisy(std::size_t n, std::uint64_t seed, double mean, double sigma) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(mean, sigma);
  std::vector<double> y(n);
  for (double& v : y) v = g(rng);
  return y;
}

TEST(LowpassStreaming, FftBlocksEqualTheDirectSumAtEveryLengthAndBoundary) {
  const std::vector<double> h = sinc_lowpass(5.0, 600.0, 601);
  // Lengths around the short-log switch (2·half + 1 = 601), one FFT block (8192 − 600 = 7592)
  // and its multiples, so every boundary case of the in-place blocks is met.
  for (std::size_t n : {2u, 300u, 601u, 602u, 603u, 7592u, 7593u, 15184u, 15185u, 20011u}) {
    const std::vector<double> x = noisy(n, n, 9.79, 0.01);
    std::vector<double> y = x;
    filter_zero_phase(y, h);
    const std::vector<double> ref = direct_filter(x, h);
    // Rounding of a 8192-point FFT: ~1e-15 of the signal (9.8) per stage, 13 stages.
    for (std::size_t k = 0; k < n; ++k) ASSERT_NEAR(y[k], ref[k], 1e-12) << "n " << n << " k " << k;
  }
}

TEST(LowpassStreaming, ShortTapsTakeTheDirectBlocks) {
  const std::vector<double> h = sinc_lowpass(20.0, 200.0, 31);
  for (std::size_t n : {5u, 31u, 32u, 4096u, 4097u, 9000u}) {
    const std::vector<double> x = noisy(n, 7 + n, -0.3, 1.0);
    std::vector<double> y = x;
    filter_zero_phase(y, h);
    const std::vector<double> ref = direct_filter(x, h);
    for (std::size_t k = 0; k < n; ++k) ASSERT_NEAR(y[k], ref[k], 1e-13) << "n " << n << " k " << k;
  }
}

// The rule as written in the paper's terms, with a median taken afresh for each sample.
std::vector<bool> reference_flags(const std::vector<double>& y, std::size_t window, double k_sigma) {
  const std::size_t n = y.size(), h = window / 2;
  std::vector<double> dev(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> w(y.begin() + static_cast<long>(k >= h ? k - h : 0),
                          y.begin() + static_cast<long>(std::min(n, k + h + 1)));
    std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
    dev[k] = std::abs(y[k] - w[w.size() / 2]);
  }
  std::vector<double> s = dev;
  std::nth_element(s.begin(), s.begin() + static_cast<long>(n / 2), s.end());
  const double robust = 1.4826 * s[n / 2];
  double sum2 = 0.0;
  std::size_t used = 0;
  for (double d : dev)
    if (d <= 10.0 * robust) sum2 += d * d, ++used;
  const double limit = k_sigma * std::sqrt(sum2 / static_cast<double>(used));
  std::vector<bool> bad(n);
  for (std::size_t k = 0; k < n; ++k) bad[k] = dev[k] > limit;
  return bad;
}

TEST(OutlierStreaming, SlidingMedianRuleFlagsWhatTheFreshMedianRuleFlags) {
  std::vector<double> y = noisy(50'000, 11, 0.0, 1.0);
  for (std::size_t k = 0; k < y.size(); k += 997) y[k] += 8.0;  // spikes
  for (std::size_t k = 20'000; k < 20'040; ++k) y[k] = 0.25;    // a stuck stretch: ties in the window
  for (std::size_t k = 40'000; k < 40'500; ++k) y[k] = std::round(4.0 * y[k]) / 4.0;  // coarse quantization: many ties
  for (std::size_t window : {3u, 11u, 12u, 51u}) {
    OutlierOptions o;
    o.local_window = window;
    std::vector<double> scratch;
    const std::vector<bool> flags = outlier_flags(y, o, scratch);
    const std::vector<bool> ref = reference_flags(y, window, o.k_sigma);
    ASSERT_EQ(flags, ref) << "window " << window;
    EXPECT_GE(std::count(flags.begin(), flags.end(), true), 50) << "the spikes are found";
  }
  // Across the chunks the rule is split into (2^20 samples) the windows join up.
  std::vector<double> big = noisy((1u << 20) + 37, 5, 1.0, 0.1);
  OutlierOptions o;
  o.local_window = 11;
  std::vector<double> scratch;
  EXPECT_EQ(outlier_flags(big, o, scratch), reference_flags(big, 11, 3.0));
}

TEST(OutlierStreaming, CleanedReaderInterpolatesEachRunBetweenItsGoodNeighbours) {
  const std::vector<double> y = {0.0, 10.0, 99.0, 99.0, 40.0, 50.0, 99.0, 99.0};
  const std::vector<bool> bad = {false, false, true, true, false, false, true, true};
  CleanedReader r(y, bad);
  const std::vector<double> want = {0.0,  10.0, 20.0, 30.0,
                                    40.0, 50.0, 50.0, 50.0};  // the last run: the nearest good one
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_DOUBLE_EQ(r(k), want[k]) << k;
  const std::vector<bool> all(3, true);
  const std::vector<double> three = {1.0, 2.0, 3.0};
  CleanedReader none(three, all);
  EXPECT_EQ(none(1), 2.0);  // no good sample at all: left as it is
  const std::vector<double> leading = {99.0, 99.0, 5.0};
  const std::vector<bool> first_two = {true, true, false};
  CleanedReader lead(leading, first_two);
  EXPECT_EQ(lead(0), 5.0);
}

}  // namespace
}  // namespace inswb::align
