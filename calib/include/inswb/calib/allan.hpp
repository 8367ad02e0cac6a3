#pragma once
// Frequency-stability statistics of inertial rate data (IEEE Std 952-1997 Annex C; NIST SP 1065,
// Riley 2008, §5.2). Everything works on the phase (integrated rate) x, the form in which the
// estimators are exact differences:  x_0 = 0, x_{k+1} = x_k + (y_k − ȳ)·τ0.
// For a gyro, y is the rate [rad/s] and x the angle [rad]; for an accelerometer m/s² and m/s.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace inswb::calib {

enum class Statistic { kAdev, kOadev, kMdev, kTdev, kHdev, kOhdev };
const char* statistic_name(Statistic s);
/// Order of the phase difference: 2 for the Allan family, 3 for Hadamard.
int difference_order(Statistic s);
bool is_overlapping(Statistic s);
bool is_modified(Statistic s);

enum class TauGrid { kLog, kOctave, kDecade, kAll };
struct TauGridOptions {
  TauGrid grid = TauGrid::kLog;
  int per_decade = 10;  // kLog: averaging factors rounded from 10^(i/per_decade), duplicates removed
};

/// The averaging factors m with at least one term of `s` for N phase points.
std::vector<std::size_t> averaging_factors(std::size_t n_phase, Statistic s, const TauGridOptions& grid);

/// Σ of the squared differences and their count, before normalization: logs with gaps are
/// split into contiguous stretches whose sums add (DESIGN "Bad input": never average over gaps).
struct VarianceSum {
  long double sum = 0.0L;
  std::size_t terms = 0;
};

/// Raw sums of `s` at each m for one contiguous phase series (N = x.size() points).
/// Work is split over `threads` (≥ 1); `progress(done, total)` is called between averaging
/// factors and may throw to cancel.
std::vector<VarianceSum> variance_sums(const std::vector<double>& x, Statistic s, const std::vector<std::size_t>& ms,
                                       int threads = 1,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {});

/// variance_sums for a caller done with x, which it overwrites: OADEV factors above 2^18 read a
/// 32-bit fixed-point phase written over x (half the bytes from memory). Their deviations move by
/// at most 2^-16 of themselves (a bound checked per factor); a factor that cannot keep it is left
/// at zero terms and listed in `redo`, for the caller to compute with variance_sums on a rebuilt
/// phase.
struct ConsumedSums {
  std::vector<VarianceSum> sums;
  std::vector<std::size_t> redo;  // indices into the factors
};
ConsumedSums variance_sums_consuming(std::vector<double>& x, Statistic s, const std::vector<std::size_t>& ms,
                                     int threads = 1,
                                     const std::function<void(std::size_t, std::size_t)>& progress = {});

/// The deviation from summed terms at τ = m·τ0 (NIST SP 1065 eqs. 10, 14, 15, 17, 18, 20).
double deviation(const VarianceSum& v, Statistic s, std::size_t m, double tau0_s);

/// x from rate samples: x_0 = 0, x_{k+1} = x_k + (y_k − ȳ)·τ0, mean removed and accumulated with
/// Neumaier's compensated summation (safe for 24 h logs).
std::vector<double> phase_from_rate(const double* y, std::size_t n, double tau0_s);
/// The same into a reused buffer; `scale` is τ0 for rates and 1 for per-sample increments.
/// `sum_y`, when the caller knows Σ y already, spares the pass that computes the mean; `read`,
/// when given, copies y[0, count) from `from` into a buffer (LogView::read_out for a mapped log)
/// for the pass that builds x, instead of reading y in place.
void phase_into(const double* y, std::size_t n, double scale, std::vector<double>& x,
                std::optional<double> sum_y = std::nullopt,
                const std::function<void(const double* from, std::size_t count, double* into)>& read = {});

}  // namespace inswb::calib
