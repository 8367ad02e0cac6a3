#pragma once
// Bit-reproducible math for the simulator. IEEE 754 guarantees +, −, ×, ÷ and sqrt to be
// correctly rounded, but not log, sin or cos: libms differ in the last ulp. These functions use
// only the guaranteed operations, so a seed gives the same bits with any compiler or library
// (built with -std=c++17, i.e. without FMA contraction). Accuracy: within 2 ulp (tested).
#include <cstdint>
#include <random>

namespace inswb::det {

/// Natural logarithm for finite x > 0 (frexp range reduction, atanh series).
double log(double x);
/// e^x for |x| < 700 (Cody–Waite reduction by ln 2, Taylor series on |r| ≤ ln2/2).
double exp(double x);
/// sin and cos of x; exact range reduction for |x| < 1e5, gradual loss beyond.
void sincos(double x, double* s, double* c);
double sin(double x);
double cos(double x);
/// sin(2π·p) and cos(2π·p) for a phase in turns: reduces p exactly to [0, 1) first, so
/// long-running oscillators keep full accuracy.
void sincos_turns(double p, double* s, double* c);

/// SplitMix64 (Steele, Lea & Flood 2014): derives independent 64-bit seeds from one seed.
std::uint64_t splitmix64(std::uint64_t& state);

/// The simulator's random source: std::mt19937_64 (its sequence is fixed by the C++ standard,
/// [rand.predef]: the 10000th output is 9981545732273789042) with our own transforms.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform on [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal, Marsaglia polar method with det::log.
  double gaussian();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace inswb::det
