// The bit-reproducible math: accuracy against the libm, and the engine pinned by the standard.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/devices/det_math.hpp>
#include <random>

namespace inswb {
namespace {

TEST(DetMath, LogExpSinCosWithinTwoUlpOfLibm) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = std::ldexp(std::abs(U(gen)) + 1e-300, static_cast<int>(U(gen) * 60));
    EXPECT_NEAR(det::log(x), std::log(x), 4e-16 * std::max(1.0, std::abs(std::log(x))));
    const double a = U(gen) * 700.0;
    EXPECT_NEAR(det::exp(a), std::exp(a), 4e-16 * std::exp(a));
    const double t = U(gen) * 1000.0;
    double s = 0, c = 0;
    det::sincos(t, &s, &c);
    EXPECT_NEAR(s, std::sin(t), 5e-16);
    EXPECT_NEAR(c, std::cos(t), 5e-16);
  }
  double s = 0, c = 0;
  det::sincos_turns(1e7 + 0.25, &s, &c);  // a long-running oscillator keeps its phase exact
  EXPECT_NEAR(s, 1.0, 1e-15);
  EXPECT_NEAR(c, 0.0, 1e-15);
}

TEST(DetMath, EngineSequenceIsFixedByTheStandard) {
  // [rand.predef]: the 10000th output of a default-seeded mt19937_64 is 9981545732273789042.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
}

TEST(DetMath, GaussianMomentsAndTail) {
  det::Rng rng(12345);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double g = rng.gaussian();
    sum += g;
    sum2 += g * g;
    sum4 += g * g * g * g;
    beyond3 += std::abs(g) > 3.0;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));             // 5σ of the sample mean
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));        // 5σ of the sample variance
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));  // kurtosis of a normal is 3
  const double p3 = 0.0026997960632601866;                // P(|Z| > 3)
  EXPECT_NEAR(beyond3 / double(n), p3, 5.0 * std::sqrt(p3 / n));
}

TEST(DetMath, SeedsAreReproducibleAndDistinct) {
  det::Rng a(99), b(99), c(100);
  for (int i = 0; i < 100; ++i) {
    const double x = a.gaussian();
    EXPECT_EQ(x, b.gaussian());
    EXPECT_NE(x, c.gaussian());
  }
  std::uint64_t s1 = 5, s2 = 5;
  EXPECT_EQ(det::splitmix64(s1), det::splitmix64(s2));
  EXPECT_NE(det::splitmix64(s1), det::splitmix64(s2 = 6));
}

}  // namespace
}  // namespace inswb
