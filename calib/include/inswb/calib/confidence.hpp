#pragma once
// Confidence of the deviations: equivalent degrees of freedom (Greenhall & Riley 2003,
// "Uncertainty of stability variances based on finite differences", 35th PTTI; NIST SP 1065
// §5.3), χ² intervals, and power-law noise identification by lag-1 autocorrelation (Riley &
// Greenhall 2004, "Power law noise identification using the lag 1 autocorrelation").
#include <cstddef>
#include <inswb/calib/allan.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::calib {

/// EDF of a difference variance for power-law noise S_y(f) ∝ f^α, α in −4..2 with α + 2d > 1:
/// d = 2 (Allan) or 3 (Hadamard), averaging factor m, N phase points.
/// Throws std::invalid_argument outside that domain or when there is no term.
double greenhall_edf(int alpha, int d, std::size_t m, std::size_t n_phase, bool overlapping, bool modified);
/// The EDF of statistic `s` (TDEV has that of MDEV).
double edf_of(Statistic s, int alpha, std::size_t m, std::size_t n_phase);

/// The p-quantile of a χ² distribution with `dof` degrees of freedom (dof > 0).
double chi2_quantile(double p, double dof);
/// The regularized lower incomplete gamma function P(a, x).
double gamma_p(double a, double x);

/// 1σ: erf(1/√2) = 0.682689492137086.
inline constexpr double kOneSigma = 0.682689492137086;
struct Interval {
  double lo = 0.0, hi = 0.0;
};
/// σ √(edf / χ²_{(1+c)/2}) ... σ √(edf / χ²_{(1−c)/2}): the two-sided interval at level c.
Interval chi2_interval(double dev, double edf, double confidence = kOneSigma);

/// The levels a verdict may be given at (`--confidence`, `stages.allan.confidence`); the word
/// 0.68 names the 1σ level kOneSigma.
inline constexpr double kConfidenceLevels[] = {kOneSigma, 0.90, 0.95, 0.99};
/// The level a user's number names: 0.68 → kOneSigma, 0.90, 0.95, 0.99 (and each level itself);
/// nothing for any other number.
std::optional<double> confidence_level(double nominal);
/// One of kConfidenceLevels exactly.
bool is_confidence_level(double level);
/// "0.68, 0.90, 0.95, 0.99", for messages.
std::string confidence_levels_text();
/// How the level is named to a reader: "68 %", "90 %", "95 %", "99 %".
std::string confidence_label(double level);
/// The word that names the level on a command line: "0.68", "0.9", "0.95", "0.99".
std::string confidence_word(double level);
/// z with P(|Z| ≤ z) = level for a standard normal Z: the half-width, in σ, of a two-sided
/// Gaussian interval at that level; exactly 1 at kOneSigma.
double two_sided_z(double level);

struct NoiseType {
  int alpha = 0;                // rounded power-law exponent of S_y
  double alpha_estimate = 0.0;  // before rounding
  bool identified = false;      // false: too few points (N/m ≤ 30); alpha is then a fallback
};
/// Lag-1 ACF identification at averaging factor m from phase x: the frequency averages over m
/// (first differences of x decimated by m) are differenced until the lag-1 autocorrelation
/// ρ₁/(1+ρ₁) falls below 0.25 (at most twice); α = −2(δ + d) rounded.
NoiseType identify_noise(const std::vector<double>& x, std::size_t m);
/// The same with a caller's scratch buffer (resized as needed), for loops over many factors.
NoiseType identify_noise(const std::vector<double>& x, std::size_t m, std::vector<double>& scratch);

}  // namespace inswb::calib
