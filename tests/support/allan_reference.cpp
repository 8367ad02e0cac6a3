#include "allan_reference.hpp"

#include <cmath>
#include <stdexcept>

namespace inswb::testsupport {

double overlapping_adev(const std::vector<double>& y, std::size_t m) {
  const std::size_t n = y.size();
  if (m == 0 || 2 * m >= n) throw std::invalid_argument("overlapping_adev: m out of range");
  // Angle (phase) x_k = Σ y dt, then σ² = Σ (x_{k+2m} − 2x_{k+m} + x_k)² / (2 m² (N − 2m)).
  long double mean = 0.0L;
  for (double v : y) mean += v;
  mean /= static_cast<long double>(n);
  std::vector<double> x(n + 1, 0.0);
  long double acc = 0.0L;
  for (std::size_t k = 0; k < n; ++k) {
    acc += y[k] - mean;  // the mean cancels in the second difference; removing it keeps digits
    x[k + 1] = static_cast<double>(acc);
  }
  long double sum = 0.0L;
  for (std::size_t k = 0; k + 2 * m <= n; ++k) {
    const double d = x[k + 2 * m] - 2.0 * x[k + m] + x[k];
    sum += static_cast<long double>(d) * d;
  }
  const double terms = static_cast<double>(n + 1 - 2 * m);
  return std::sqrt(static_cast<double>(sum) / (2.0 * static_cast<double>(m * m) * terms));
}

}  // namespace inswb::testsupport
