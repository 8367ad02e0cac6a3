// The envelope of long series (envelope.hpp).
#include "envelope.hpp"

#include <algorithm>
#include <cmath>

namespace inswb::report::detail {

std::vector<std::size_t> envelope_indices(std::size_t n, const std::vector<std::vector<double>>& ys,
                                          std::size_t max_points) {
  std::vector<std::size_t> idx;
  if (n <= max_points || ys.empty()) {
    for (std::size_t i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  const std::size_t buckets = std::max<std::size_t>(1, (max_points - 2) / (2 * ys.size()));
  for (const auto& y : ys) {
    std::size_t first = n, last = n;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(y[i])) last = i, first = std::min(first, i);
    if (first == n) continue;
    idx.push_back(first), idx.push_back(last);
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
      std::size_t at_min = n, at_max = n;
      for (std::size_t i = lo; i < hi; ++i) {
        if (!std::isfinite(y[i])) continue;
        if (at_min == n || y[i] < y[at_min]) at_min = i;
        if (at_max == n || y[i] > y[at_max]) at_max = i;
      }
      if (at_min != n) idx.push_back(at_min), idx.push_back(at_max);
    }
  }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}

}  // namespace inswb::report::detail
