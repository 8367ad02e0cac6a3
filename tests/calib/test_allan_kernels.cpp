// The fast paths of the Allan computation against the textbook sums they replace: the folded
// large-factor pass, the blocked small-factor pass, the thread split over axes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <inswb/calib/allan.hpp>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <random>

namespace inswb::calib {
namespace {

// A random-walk phase (white frequency noise) of n points, seeded.
std::vector<double> random_phase(std::size_t n, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::vector<double> y(n - 1);
  for (double& v : y) v = noise(gen) + 0.02;  // an offset: the phase's mean is removed, not assumed zero
  return phase_from_rate(y.data(), y.size(), 1.0 / 600.0);
}

long double textbook_sum(const std::vector<double>& x, std::size_t m) {
  long double s = 0.0L;
  for (std::size_t k = 0; k + 2 * m < x.size(); ++k) {
    const long double d = static_cast<long double>(x[k + 2 * m]) - 2.0L * x[k + m] + x[k];
    s += d * d;
  }
  return s;
}

TEST(AllanKernels, EveryOadevPathEqualsTheTextbookSum) {
  const auto x = random_phase(1'200'001, 7);
  // Small factors (blocked pass), both sides of the blocked/folded switch, factors wider than
  // the remaining terms (K < m: one partial chunk), and the largest factor.
  const std::vector<std::size_t> ms = {1, 2, 7, 31, 1000, 32768, 262144, 262145, 300001, 450000, 599999, 600000};
  for (int threads : {1, 3}) {
    const auto sums = variance_sums(x, Statistic::kOadev, ms, threads);
    for (std::size_t i = 0; i < ms.size(); ++i) {
      ASSERT_EQ(sums[i].terms, x.size() - 2 * ms[i]) << "m " << ms[i];
      // Blocks of at most 4096 terms are summed in double (relative error ≤ 4096 ε ≈ 1e-12 for
      // positive terms), their totals in long double.
      const long double ref = textbook_sum(x, ms[i]);
      EXPECT_NEAR(static_cast<double>(sums[i].sum / ref), 1.0, 1e-12) << "m " << ms[i] << " threads " << threads;
    }
  }
}

TEST(AllanKernels, NonOverlappingAndHadamardAgreeWithTheirDefinitions) {
  const auto x = random_phase(20'001, 3);
  for (std::size_t m : {1u, 5u, 999u}) {
    long double adev = 0.0L, ohdev = 0.0L;
    std::size_t adev_terms = 0;
    for (std::size_t k = 0; k + 2 * m < x.size(); k += m, ++adev_terms) {
      const long double d = static_cast<long double>(x[k + 2 * m]) - 2.0L * x[k + m] + x[k];
      adev += d * d;
    }
    for (std::size_t k = 0; k + 3 * m < x.size(); ++k) {
      const long double d = static_cast<long double>(x[k + 3 * m]) - 3.0L * x[k + 2 * m] + 3.0L * x[k + m] - x[k];
      ohdev += d * d;
    }
    const auto a = variance_sums(x, Statistic::kAdev, {m})[0];
    const auto h = variance_sums(x, Statistic::kOhdev, {m})[0];
    EXPECT_EQ(a.terms, adev_terms);
    EXPECT_NEAR(static_cast<double>(a.sum / adev), 1.0, 1e-13);
    EXPECT_NEAR(static_cast<double>(h.sum / ohdev), 1.0, 1e-13);
  }
}

// The exponent e of the fixed-point phase (|x| < 2^(e+28)), as the consuming pass chooses it.
int fixed_exponent(const std::vector<double>& x) {
  double largest = 0.0;
  for (double v : x) largest = std::max(largest, std::abs(v));
  int top = 0;
  std::frexp(largest, &top);
  return top - 28;
}

// Each value of the fixed-point phase is off by at most 2^(e−1), each second difference by 2^(e+1),
// so a deviation moves by at most 2^(e+1)·√K / ‖d‖ of itself (the triangle inequality on ‖d‖).
double rounding_bound(const std::vector<double>& x, std::size_t m) {
  const std::size_t K = x.size() - 2 * m;
  return std::ldexp(1.0, fixed_exponent(x) + 1) *
         std::sqrt(static_cast<double>(K) / static_cast<double>(textbook_sum(x, m)));
}

TEST(AllanKernels, TheFixedPointPassStaysWithinItsRoundingBound) {
  const auto x = random_phase(1'200'001, 7);
  const std::vector<std::size_t> ms = {1000, 262144, 262145, 300001, 450000, 599999, 600000};
  std::vector<double> consumed = x;
  const auto [sums, redo] = variance_sums_consuming(consumed, Statistic::kOadev, ms, 2);
  EXPECT_LE(redo.size(), 2u);  // only a factor of one or three terms can fall short by chance
  for (std::size_t i = 0; i < ms.size(); ++i) {
    if (std::find(redo.begin(), redo.end(), i) != redo.end()) {
      EXPECT_GE(ms[i], 599999u);
      EXPECT_EQ(sums[i].terms, 0u) << "a factor handed back carries no sum";
      continue;
    }
    ASSERT_EQ(sums[i].terms, x.size() - 2 * ms[i]) << "m " << ms[i];
    const double exact = std::sqrt(static_cast<double>(textbook_sum(x, ms[i]) / sums[i].sum));
    const double bound = ms[i] <= 262144 ? 1e-12 : rounding_bound(x, ms[i]);  // small factors stay in double
    EXPECT_LE(bound, std::ldexp(1.0, -16)) << "m " << ms[i];
    EXPECT_NEAR(exact, 1.0, bound) << "m " << ms[i];
  }
}

// A phase sinusoid whose period is an averaging factor cancels in that factor's differences,
// leaving only a small noise far below the phase's range: the fixed-point rounding could move
// that deviation by percents, so the factor is handed back.
std::vector<double> sinusoid_rates(std::size_t n, std::size_t period, double noise_sigma, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k)
    y[k] = 1e-3 * std::cos(2.0 * M_PI * static_cast<double>(k % period) / static_cast<double>(period)) + noise(gen);
  return y;
}

TEST(AllanKernels, ANonFinitePhaseIsNotRoundedIntoNumbers) {
  // A NaN has no fixed-point value: the large factors stay in double, whose sums carry it.
  auto x = random_phase(700'001, 5);
  x[400'000] = std::nan("");
  const auto [sums, redo] = variance_sums_consuming(x, Statistic::kOadev, {300000}, 1);
  EXPECT_TRUE(redo.empty());
  EXPECT_TRUE(std::isnan(static_cast<double>(sums[0].sum)));
}

TEST(AllanKernels, AFactorTheFixedPointCannotResolveIsHandedBack) {
  const std::size_t period = 300000;
  const auto y = sinusoid_rates(1'200'000, period, 6e-8, 3);
  const auto x = phase_from_rate(y.data(), y.size(), 1.0 / 600.0);
  ASSERT_GT(rounding_bound(x, period), 1e-3) << "the case must be one the fixed point cannot resolve";
  std::vector<double> consumed = x;
  const auto [sums, redo] = variance_sums_consuming(consumed, Statistic::kOadev, {262144, period}, 1);
  ASSERT_EQ(redo, std::vector<std::size_t>{1});
  EXPECT_EQ(sums[1].terms, 0u);
  EXPECT_NEAR(std::sqrt(static_cast<double>(sums[0].sum / textbook_sum(x, 262144))), 1.0, rounding_bound(x, 262144));
}

TEST(AllanKernels, TheCommandComputesAHandedBackFactorInDouble) {
  // 316228 = round(10^5.5) is on the default grid (ten factors per decade).
  const std::size_t period = 316228, n = 700'000;
  ImuLog log;
  log.source = "sinusoid";
  for (std::size_t k = 0; k < n; ++k) log.t_ns.push_back(static_cast<std::int64_t>(k) * 1'000'000'000 / 600);
  log.channel[0] = sinusoid_rates(n, period, 6e-8, 9);
  for (int c = 1; c < kChannelCount; ++c) log.channel[c].assign(n, 0.0);
  AllanOptions o;
  o.channels = {true, false, false, false, false, false};
  o.threads = 2;
  const auto r = characterize_noise(log, o);
  ASSERT_EQ(r.axes.size(), 1u);
  const auto x = phase_from_rate(log.channel[0].data(), n, r.check.tau0_s);
  ASSERT_GT(rounding_bound(x, period), 1e-3);
  const auto p = std::find_if(r.axes[0].points.begin(), r.axes[0].points.end(),
                              [&](const AllanPoint& q) { return q.m == period; });
  ASSERT_NE(p, r.axes[0].points.end());
  const double exact =
      deviation(variance_sums(x, Statistic::kOadev, {period})[0], Statistic::kOadev, period, r.check.tau0_s);
  EXPECT_NEAR(p->dev / exact, 1.0, 1e-12);
}

ImuLog six_axis_log(std::size_t n, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  ImuLog log;
  for (std::size_t k = 0; k < n; ++k) log.t_ns.push_back(static_cast<std::int64_t>(k) * 2'500'000);  // 400 Hz
  for (int c = 0; c < kChannelCount; ++c) {
    const double sigma = c < 3 ? 1e-4 : 1e-3;
    for (std::size_t k = 0; k < n; ++k) log.channel[c].push_back(sigma * noise(gen) + (c == 5 ? -9.8 : 0.0));
  }
  log.source = "six_axis_log";
  return log;
}

void expect_same_curves(const AllanResult& a, const AllanResult& b) {
  ASSERT_EQ(a.axes.size(), b.axes.size());
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    EXPECT_EQ(a.axes[i].channel, b.axes[i].channel);  // axis order, whatever finished first
    ASSERT_EQ(a.axes[i].points.size(), b.axes[i].points.size());
    for (std::size_t j = 0; j < a.axes[i].points.size(); ++j)
      EXPECT_NEAR(a.axes[i].points[j].dev / b.axes[i].points[j].dev, 1.0, 1e-14);
  }
  EXPECT_EQ(a.check.notes, b.check.notes);
}

TEST(AllanKernels, TheThreadSplitDoesNotChangeTheResult) {
  const ImuLog log = six_axis_log(200'000, 11);
  AllanOptions one, many;
  one.threads = 1;
  many.threads = 4;  // six axes: four workers of one thread
  const auto a = characterize_noise(log, one);
  ASSERT_EQ(a.axes.size(), 6u);
  expect_same_curves(a, characterize_noise(log, many));
  one.channels = many.channels = {true, false, false, false, false, false};  // one axis: one worker of four threads
  expect_same_curves(characterize_noise(log, one), characterize_noise(log, many));
}

TEST(AllanKernels, TheMappedLogGivesTheCurvesOfTheLogInMemory) {
  // The mapped path takes each axis' mean from the file checks and reads it with read(2) in
  // pieces; the in-memory path sums and reads in place. Longer than one 4 MB piece, odd length.
  const ImuLog log = six_axis_log(1'234'567, 21);
  const auto file = std::filesystem::temp_directory_path() / "inswb_allan_mapped.bin";
  write_imu_log(log, file, LogFormat::kBinary);
  AllanOptions o;
  o.threads = 2;
  const AllanResult a = characterize_noise(log, o);
  AllanResult b;
  {
    const MappedBinaryLog mapped(file);
    b = characterize_noise(mapped.view(), o, file.string());
  }
  std::filesystem::remove(file);
  ASSERT_EQ(a.axes.size(), 6u);
  ASSERT_EQ(a.axes.size(), b.axes.size());
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    ASSERT_EQ(a.axes[i].points.size(), b.axes[i].points.size());
    // The two means differ in their last bits only: a linear phase ramp, which second
    // differences cancel, so the deviations agree to rounding.
    for (std::size_t j = 0; j < a.axes[i].points.size(); ++j)
      EXPECT_NEAR(a.axes[i].points[j].dev / b.axes[i].points[j].dev, 1.0, 1e-9) << i << " " << j;
  }
}

TEST(AllanKernels, TheFirstFailingAxisIsTheOneReported) {
  // 500 s of white noise cannot resolve a rate random walk on any axis: every axis fails, and the
  // error must name gyro_x, as a sequential pass would, however the threads are scheduled.
  const ImuLog log = six_axis_log(200'000, 5);
  AllanOptions o;
  o.threads = 2;
  o.required = {kRandomWalk};
  for (int repeat = 0; repeat < 5; ++repeat) {
    try {
      characterize_noise(log, o);
      FAIL() << "a random walk was resolved from 500 s of white noise";
    } catch (const InsufficientDataError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("gyro_x:", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace inswb::calib
