#pragma once
// The k-th smallest of n values, exactly, without copying or reordering them: the medians of
// the alignment's outlier rule and of the sampling interval, taken over a log that may be
// gigabytes long, where std::nth_element would need a copy of every value. A most-significant-
// digit radix select over an order-preserving 64-bit key; the values come from a function of the
// index, so a derived quantity (|y − median|, t_k − t_{k−1}) is never stored.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace inswb {

/// A key whose unsigned order is the order of the doubles (−0 sorts just below +0; NaN above +inf).
inline std::uint64_t ordered_key(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return (u >> 63) != 0 ? ~u : u | (std::uint64_t{1} << 63);
}

inline double from_ordered_key(std::uint64_t k) {
  const std::uint64_t u = (k >> 63) != 0 ? k & ~(std::uint64_t{1} << 63) : ~k;
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

inline std::uint64_t ordered_key(std::int64_t x) { return static_cast<std::uint64_t>(x) ^ (std::uint64_t{1} << 63); }

/// The key of rank `rank` (0-based) among key(0) … key(n − 1): what std::nth_element would place
/// at `rank`. A first pass finds the range, so that the high bits every value shares cost no
/// pass; then 12-bit digits (an L1-sized histogram) until at most 2^15 candidates are left, which
/// are gathered and selected directly: for sensor noise, three passes in all. Throws
/// std::invalid_argument when rank ≥ n.
template <class KeyOf>
std::uint64_t select_key(std::size_t n, std::size_t rank, const KeyOf& key) {
  if (rank >= n) throw std::invalid_argument("select_key: rank beyond the values");
  constexpr int kDigit = 12;
  constexpr std::size_t kGather = std::size_t{1} << 15;
  std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t u = key(i);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  if (lo == hi) return lo;  // every value equal (a uniformly sampled log's intervals)
  int known = __builtin_clzll(lo ^ hi);  // high bits shared by every value
  std::uint64_t prefix = known == 0 ? 0 : lo >> (64 - known);
  std::size_t candidates = n;
  std::vector<std::size_t> hist(std::size_t{1} << kDigit);
  while (known < 64) {
    const auto matches = [&](std::uint64_t u) { return known == 0 || (u >> (64 - known)) == prefix; };
    if (candidates <= kGather) {
      std::vector<std::uint64_t> left;
      left.reserve(candidates);
      for (std::size_t i = 0; i < n; ++i)
        if (const std::uint64_t u = key(i); matches(u)) left.push_back(u);
      std::nth_element(left.begin(), left.begin() + static_cast<std::ptrdiff_t>(rank), left.end());
      return left[rank];
    }
    const int width = std::min(kDigit, 64 - known), shift = 64 - known - width;
    const std::uint64_t mask = (std::uint64_t{1} << width) - 1;
    std::fill(hist.begin(), hist.end(), std::size_t{0});
    for (std::size_t i = 0; i < n; ++i)
      if (const std::uint64_t u = key(i); matches(u)) ++hist[(u >> shift) & mask];
    std::size_t bin = 0;
    while (rank >= hist[bin]) rank -= hist[bin++];
    candidates = hist[bin];
    prefix = (prefix << width) | bin;
    known += width;
  }
  return prefix;
}

/// The median as nth_element gives it: the value of rank n/2 (the upper one for even n).
template <class ValueOf>
double median_of(std::size_t n, const ValueOf& value) {
  return from_ordered_key(select_key(n, n / 2, [&](std::size_t i) { return ordered_key(static_cast<double>(value(i))); }));
}

}  // namespace inswb
