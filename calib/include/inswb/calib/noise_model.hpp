#pragma once
// The IEEE Std 952-1997 (Annex C) noise terms of one axis from its Allan deviation:
//   σ²(τ) = 3Q²/τ² + N²/τ + (2 ln2/π) B² + K²τ/3 + R²τ²/2                    (C.2 … C.6)
// Q quantization [rad or m/s], N white (ARW/VRW) [rad/s/√Hz or m/s²/√Hz], B bias instability
// [rad/s or m/s²], K rate random walk [rad/s²/√Hz or m/s³/√Hz], R rate ramp [rad/s² or m/s³].
#include <array>
#include <cstddef>
#include <inswb/calib/confidence.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::calib {

/// √(2 ln 2 / π): the flat Allan-deviation floor of bias instability B is this × B (IEEE 952 C.4).
inline constexpr double kFlickerFloor = 0.6642824702679973;

struct AllanPoint {
  double tau_s = 0.0;
  std::size_t m = 0;
  double dev = 0.0;           // σ(τ)
  double lo = 0.0, hi = 0.0;  // two-sided χ² bounds at the run's level (AllanOptions::confidence)
  double edf = 0.0;
  int alpha = 0;          // noise type used for the EDF
  std::size_t terms = 0;  // number of squared differences (overlapping "clusters")
};

enum Term : int { kQuantization = 0, kWhite, kBiasInstability, kRandomWalk, kRateRamp, kTermCount };
const char* term_name(Term t);  // "quantization", "white", "bias_instability", "random_walk", "rate_ramp"

struct TermEstimate {
  double value = 0.0;         // best estimate (≥ 0)
  double lo = 0.0, hi = 0.0;  // two-sided bounds at NoiseFitOptions::confidence
  bool identifiable =
      false;         // false: the data cannot support it; `value` is then 0 or the fit's value and `hi` an upper bound
  std::string note;  // why, when not identifiable
};

struct NoiseFitOptions {
  /// Variance inflation for the correlation of neighbouring deviations; 0: the number of τ
  /// values per octave of the grid (checked by seeded Monte Carlo coverage, tests/calib).
  double covariance_inflation = 0.0;
  /// The two-sided level of the terms' lo/hi: the squared coefficient ± z σ (two_sided_z). Model
  /// selection keeps its own 1σ rule, so the terms chosen do not depend on it.
  double confidence = kOneSigma;
};

struct NoiseFit {
  std::array<TermEstimate, kTermCount> terms;
  double reduced_chi2 = 0.0;  // of the log residuals against their EDF-based spread
  int iterations = 0;
  bool converged = false;
  std::string solver;  // Ceres' one-line report
};

/// Weighted least squares of log σ² with non-negative terms (Ceres, bounds), weights from the
/// EDF. Needs ≥ 3 points; throws std::invalid_argument otherwise.
NoiseFit fit_noise_terms(const std::vector<AllanPoint>& points, const NoiseFitOptions& options = {});

/// The model σ(τ) of a fit.
double model_deviation(const NoiseFit& fit, double tau_s);

/// IEEE 952 read-offs: N on the −½ slope line at τ = 1 s, B = flat minimum / 0.6643, K on the +½
/// slope line at τ = 3 s. Absent when the curve has no such region.
struct ReadOffs {
  std::optional<double> white, bias_instability, random_walk;
  double tau_at_minimum_s = 0.0;
  bool minimum_is_interior = false;  // false: the curve still falls at the longest τ
};
ReadOffs ieee_read_offs(const std::vector<AllanPoint>& points);

}  // namespace inswb::calib
