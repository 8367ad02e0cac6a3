#pragma once
// The k-th smallest of n values, exactly, without copying or reordering them: the medians of
// the alignment's outlier rule and of the sampling interval, taken over a log that may be
// gigabytes long, where std::nth_element would need a copy of every value. A most-significant-
// digit radix select over an order-preserving 64-bit key, after a sampled bracket that usually
// settles it in one pass; the values come from a function of the index, so a derived quantity
// (|y − median|, t_k − t_{k−1}) is never stored.
#include <algorithm>
#include <cmath>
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

namespace detail {

// The exact select whatever the values: a first pass finds the range, so that the high bits every
// value shares cost no pass; then 12-bit digits (an L1-sized histogram) until at most 2^15
// candidates are left, which are gathered and selected directly.
template <class KeyOf>
std::uint64_t radix_select_key(std::size_t n, std::size_t rank, const KeyOf& key) {
  constexpr int kDigit = 12;
  constexpr std::size_t kGather = std::size_t{1} << 15;
  std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t u = key(i);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  if (lo == hi) return lo;               // every value equal (a uniformly sampled log's intervals)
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

}  // namespace detail

/// The key of rank `rank` (0-based) among key(0) … key(n − 1): what std::nth_element would place
/// at `rank`. A strided sample of 2^16 keys brackets the rank (±4 standard deviations of its
/// sampled position), and one pass counts the keys below the bracket and gathers those inside it
/// (about 3 % of them), among which the answer is selected directly: one pass over the values
/// instead of the radix select's four, to which it falls back when the sample misled it (values
/// periodic with the stride, or an eighth of them inside the bracket). Exact either way. Throws
/// std::invalid_argument when rank ≥ n.
template <class KeyOf>
std::uint64_t select_key(std::size_t n, std::size_t rank, const KeyOf& key) {
  if (rank >= n) throw std::invalid_argument("select_key: rank beyond the values");
  constexpr std::size_t kSample = std::size_t{1} << 16;
  if (n <= 4 * kSample) return detail::radix_select_key(n, rank, key);
  const std::size_t stride = n / kSample;
  std::vector<std::uint64_t> sample(kSample);
  for (std::size_t i = 0; i < kSample; ++i) sample[i] = key(i * stride);
  std::sort(sample.begin(), sample.end());
  const double at = static_cast<double>(rank) / static_cast<double>(n) * static_cast<double>(kSample);
  const double margin = 4.0 * std::sqrt(static_cast<double>(kSample)) + 1.0;  // 4σ of a binomial position, at most
  const std::uint64_t lo = sample[static_cast<std::size_t>(std::max(0.0, at - margin))];
  const std::uint64_t hi = sample[static_cast<std::size_t>(std::min(static_cast<double>(kSample - 1), at + margin))];
  std::size_t below = 0, at_lo = 0, at_hi = 0;
  const std::size_t room = n / 8;  // more inside means a misleading sample: never a copy of the values
  std::vector<std::uint64_t> inside;
  inside.reserve(n / 16);
  bool overflow = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t u = key(i);
    below += u < lo;
    at_lo += u == lo;
    at_hi += u == hi && hi != lo;
    if (u > lo && u < hi) {
      if (inside.size() < room)
        inside.push_back(u);
      else
        overflow = true;
    }
  }
  std::size_t r = rank;
  if (overflow || r < below) return detail::radix_select_key(n, rank, key);
  if ((r -= below) < at_lo) return lo;
  if ((r -= at_lo) < inside.size()) {
    std::nth_element(inside.begin(), inside.begin() + static_cast<std::ptrdiff_t>(r), inside.end());
    return inside[r];
  }
  if ((r -= inside.size()) < at_hi) return hi;
  return detail::radix_select_key(n, rank, key);
}

/// The median as nth_element gives it: the value of rank n/2 (the upper one for even n).
template <class ValueOf>
double median_of(std::size_t n, const ValueOf& value) {
  return from_ordered_key(
      select_key(n, n / 2, [&](std::size_t i) { return ordered_key(static_cast<double>(value(i))); }));
}

}  // namespace inswb
