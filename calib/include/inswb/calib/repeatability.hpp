#pragma once
// How much a parameter of one unit scatters from session to session (turn-on bias repeatability,
// scale-factor stability), from the per-session estimates and their own σ: the sample standard
// deviation s over n sessions, with the measurement noise removed in quadrature, and 68 %
// bounds from s²(n − 1)/σ² ~ χ²(n − 1) (e.g. IEEE Std 952-1997 §A; any statistics text).
#include <cstddef>
#include <string>
#include <vector>

namespace inswb::calib {

struct Repeatability {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;                // sample standard deviation of the values
  double measurement_sigma = 0.0;  // RMS of the sessions' own 1σ
  /// √max(0, s² − σ̄²): the scatter of the unit itself; lo/hi its 68 % bounds, the χ² bounds of
  /// the total scatter with the same measurement noise removed (lo may be 0).
  double value = 0.0, lo = 0.0, hi = 0.0;
  bool determined = false;  // n ≥ 2
  std::string note;         // why not, or what limits it
};

/// `sigmas` may be empty (no measurement σ known) or one per value.
Repeatability repeatability(const std::vector<double>& values, const std::vector<double>& sigmas);

}  // namespace inswb::calib
