// The estimators as sums of squared phase differences (NIST SP 1065 §5.2):
//   OADEV: Σ_{i=0}^{N−2m−1} (x_{i+2m} − 2x_{i+m} + x_i)²          / (2 τ² (N − 2m))
//   ADEV:  the same over i = 0, m, 2m, ...                          / (2 τ² n)
//   MDEV:  Σ_{j=0}^{N−3m} (Σ_{i=j}^{j+m−1} x_{i+2m} − 2x_{i+m} + x_i)² / (2 m² τ² (N − 3m + 1))
//   TDEV:  τ/√3 · MDEV
//   OHDEV: Σ_{i=0}^{N−3m−1} (x_{i+3m} − 3x_{i+2m} + 3x_{i+m} − x_i)² / (6 τ² (N − 3m))
//   HDEV:  the same over i = 0, m, 2m, ...
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <inswb/calib/allan.hpp>
#include <inswb/devices/memory.hpp>
#include <inswb/devices/parallel.hpp>
#include <inswb/devices/vector_clones.hpp>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace inswb::calib {
namespace {

// Σ_{k=begin}^{end−1} (x_{k+2m} − 2x_{k+m} + x_k)². Sixteen accumulators in two 8-lane GCC
// generic vectors, accumulator j taking the terms k ≡ begin + j (mod 16), summed in a fixed order
// at the end: the baseline, AVX2 and AVX-512 clones add the same numbers in the same order (and
// this file is compiled without FMA contraction), so every machine prints the same deviations to
// the last bit.
using Lanes = double __attribute__((vector_size(64)));

inline Lanes load_lanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// `ahead`, unless null, is prefetched as the loop goes (128 bytes per 16 terms): the folded pass
// points it at the next window it will read from memory, which the hardware prefetcher cannot
// guess. (The test is hoisted out of the loop.)
INSWB_VECTOR_CLONES
double second_difference_block(const double* x, std::size_t m, std::size_t begin, std::size_t end,
                               const double* ahead) {
  const double* a = x;
  const double* b = x + m;
  const double* c = x + 2 * m;
  Lanes s0 = {}, s1 = {};
  std::size_t k = begin;
  for (; k + 16 <= end; k += 16) {
    if (ahead) {
      __builtin_prefetch(ahead + (k - begin));
      __builtin_prefetch(ahead + (k - begin) + 8);
    }
    const Lanes d0 = load_lanes(c + k) - 2.0 * load_lanes(b + k) + load_lanes(a + k);
    const Lanes d1 = load_lanes(c + k + 8) - 2.0 * load_lanes(b + k + 8) + load_lanes(a + k + 8);
    s0 += d0 * d0;
    s1 += d1 * d1;
  }
  double tail = 0.0;
  for (; k < end; ++k) {
    const double d = c[k] - 2.0 * b[k] + a[k];
    tail += d * d;
  }
  const Lanes s = s0 + s1;
  return (((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) + tail;
}

// Blocks of at most 16384 terms go into a long double total, so 52 M terms keep full precision;
// three such windows (384 KB) stay in a core's L2 while the fold walks on.
constexpr std::size_t kBlock = 16384;

// One large averaging factor, visited in the order k = q·m + r (r in a chunk of kBlock, then
// q = 0, 1, ...): the windows at q and q + 1 are the previous two steps' c and b windows, still in
// the cache, so each phase value comes from memory once per factor instead of three times. `block`
// sums one window (on the double phase, or on the fixed-point one below) and prefetches the next.
template <class T>
long double folded_sum(const T* x, std::size_t K, std::size_t m,
                       double (*block)(const T*, std::size_t, std::size_t, std::size_t, const T*)) {
  long double total = 0.0L;
  for (std::size_t r0 = 0; r0 < m && r0 < K; r0 += kBlock) {
    const std::size_t width = std::min(kBlock, m - r0);
    for (std::size_t k0 = r0; k0 < K; k0 += m)
      total += static_cast<long double>(block(x, m, k0, std::min(K, k0 + width), x + 3 * m + k0));
  }
  return total;
}

// The large factors again, on a 32-bit fixed-point phase q (x ≈ q·2^e, |q| ≤ 2^28): half the
// bytes from memory per term. c − 2b + a is exact in int32 (|d| ≤ 2^30) and exact as a double, so
// the only error is q's rounding, at most 2^(e−1) per value and 2^(e+1) per difference; the sums
// add in the same fixed order on every clone, like the double pass.
using Ints = std::int32_t __attribute__((vector_size(32)));

inline Ints load_ints(const std::int32_t* p) {
  Ints v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

INSWB_VECTOR_CLONES
double fixed_second_difference_block(const std::int32_t* q, std::size_t m, std::size_t begin, std::size_t end,
                                     const std::int32_t* ahead) {
  const std::int32_t* a = q;
  const std::int32_t* b = q + m;
  const std::int32_t* c = q + 2 * m;
  Lanes s0 = {}, s1 = {};
  std::size_t k = begin;
  for (; k + 16 <= end; k += 16) {
    __builtin_prefetch(ahead + (k - begin));
    const Lanes d0 = __builtin_convertvector(load_ints(c + k) - 2 * load_ints(b + k) + load_ints(a + k), Lanes);
    const Lanes d1 =
        __builtin_convertvector(load_ints(c + k + 8) - 2 * load_ints(b + k + 8) + load_ints(a + k + 8), Lanes);
    s0 += d0 * d0;
    s1 += d1 * d1;
  }
  double tail = 0.0;
  auto at = [](const std::int32_t* p) {
    std::int32_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  for (; k < end; ++k) {
    const double d = static_cast<double>(at(c + k) - 2 * at(b + k) + at(a + k));
    tail += d * d;
  }
  const Lanes s = s0 + s1;
  return (((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) + tail;
}

// The phase as q·2^e written over its own storage (q_k's four bytes land at offset 4k, below the
// double x_k still to be read), e the smallest exponent with |x| < 2^(e+28). The scaling is exact;
// rounding to the nearest integer (ties to even, the 1.5·2^52 shift) is the only error.
struct FixedPhase {
  const std::int32_t* q = nullptr;
  int exponent = 0;
};

std::optional<FixedPhase> fixed_point_over(std::vector<double>& x) {
  double largest = 0.0;
  bool finite = true;  // std::max would pass over a NaN
  for (double v : x) {
    largest = std::max(largest, std::abs(v));
    finite &= std::isfinite(v);
  }
  if (!finite || !(largest > 0.0)) return std::nullopt;  // NaN stays NaN, zero stays zero: the double pass says so
  int top = 0;
  std::frexp(largest, &top);  // largest < 2^top
  const int e = top - 28;
  if (e < -1000) return std::nullopt;  // 2^-e would overflow: such a phase stays in double
  const double scale = std::ldexp(1.0, -e);
  constexpr double kShift = 6755399441055744.0;  // 1.5·2^52: adding it rounds |v| < 2^51 to an integer
  auto* bytes = reinterpret_cast<unsigned char*>(x.data());
  const std::size_t n = x.size();
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    Lanes v;
    std::memcpy(&v, bytes + 8 * k, sizeof v);
    const Lanes r = (v * scale + kShift) - kShift;
    const Ints qi = __builtin_convertvector(r, Ints);
    std::memcpy(bytes + 4 * k, &qi, sizeof qi);
  }
  for (; k < n; ++k) {
    double v;
    std::memcpy(&v, bytes + 8 * k, sizeof v);
    const auto qi = static_cast<std::int32_t>((v * scale + kShift) - kShift);
    std::memcpy(bytes + 4 * k, &qi, sizeof qi);
  }
  return FixedPhase{reinterpret_cast<const std::int32_t*>(x.data()), e};
}

// The rounding moves ‖d‖ by at most ‖err‖ ≤ 2√K (in units of 2^e), so the deviation moves by at
// most 2/rms(d_q) of itself: kept where that is ≤ 2^-16 (1.5e-5), far inside the statistical
// uncertainty of such factors (on a 24 h log at 600 Hz they have EDF ≤ 200, a ±5 % interval);
// otherwise the factor is computed again in double.
bool fixed_point_is_exact_enough(long double sum_q, std::size_t K) {
  return sum_q >= static_cast<long double>(K) * std::ldexp(1.0L, 34);  // rms(d_q) ≥ 2^17
}

VarianceSum second_difference_sum(const double* x, std::size_t n, std::size_t m, std::size_t stride) {
  VarianceSum out;
  if (n < 2 * m + 1) return out;
  const std::size_t K = n - 2 * m;
  if (stride != 1) {
    const double* a = x;
    const double* b = x + m;
    const double* c = x + 2 * m;
    for (std::size_t k = 0; k < K; k += stride) {
      const double d = c[k] - 2.0 * b[k] + a[k];
      out.sum += static_cast<long double>(d) * d;
      ++out.terms;
    }
    return out;
  }
  out.sum = folded_sum(x, K, m, second_difference_block);
  out.terms = K;
  return out;
}

VarianceSum third_difference_sum(const double* x, std::size_t n, std::size_t m, std::size_t stride) {
  VarianceSum out;
  if (n < 3 * m + 1) return out;
  const std::size_t K = n - 3 * m;
  for (std::size_t k = 0; k < K; k += stride) {
    const double d = x[k + 3 * m] - 3.0 * x[k + 2 * m] + 3.0 * x[k + m] - x[k];
    out.sum += static_cast<long double>(d) * d;
    ++out.terms;
  }
  return out;
}

// Modified Allan: a running sum of m consecutive second differences, kept in long double.
VarianceSum modified_sum(const double* x, std::size_t n, std::size_t m) {
  VarianceSum out;
  if (n < 3 * m) return out;
  auto d = [&](std::size_t i) { return static_cast<long double>(x[i + 2 * m]) - 2.0L * x[i + m] + x[i]; };
  long double window = 0.0L;
  for (std::size_t i = 0; i < m; ++i) window += d(i);
  const std::size_t J = n - 3 * m + 1;
  for (std::size_t j = 0; j < J; ++j) {
    out.sum += window * window;
    if (j + 1 < J) window += d(j + m) - d(j);
  }
  out.terms = J;
  return out;
}

// OADEV for every small averaging factor at once, block by block: the three windows of a block
// lie within B + 2m elements (4 MB at most), so one pass through memory serves all of them from
// the L2 and L3 caches. Larger factors are folded one by one (folded_sum).
constexpr std::size_t kSharedBlock = 16384;
constexpr std::size_t kSmallFactor = 262144;

void oadev_small_factors(const std::vector<double>& x, const std::vector<std::size_t>& ms, std::size_t block_begin,
                         std::size_t block_end, std::vector<long double>& sums) {
  const std::size_t n = x.size();
  for (std::size_t base = block_begin; base < block_end; base += kSharedBlock) {
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::size_t m = ms[i];
      if (n < 2 * m + 1) continue;
      const std::size_t K = n - 2 * m;
      if (base >= K) continue;
      const std::size_t end = std::min(K, base + kSharedBlock);
      sums[i] += static_cast<long double>(second_difference_block(x.data(), m, base, end, nullptr));
    }
  }
}

VarianceSum one_sum(const std::vector<double>& x, Statistic s, std::size_t m) {
  const std::size_t n = x.size();
  switch (s) {
    case Statistic::kOadev:
      return second_difference_sum(x.data(), n, m, 1);
    case Statistic::kAdev:
      return second_difference_sum(x.data(), n, m, m);
    case Statistic::kMdev:
    case Statistic::kTdev:
      return modified_sum(x.data(), n, m);
    case Statistic::kOhdev:
      return third_difference_sum(x.data(), n, m, 1);
    case Statistic::kHdev:
      return third_difference_sum(x.data(), n, m, m);
  }
  return {};
}

std::size_t max_factor(std::size_t n_phase, Statistic s) {
  if (n_phase < 3) return 0;
  switch (s) {
    case Statistic::kMdev:
    case Statistic::kTdev:
      return n_phase / 3;
    case Statistic::kOhdev:
    case Statistic::kHdev:
      return (n_phase - 1) / 3;
    default:
      return (n_phase - 1) / 2;
  }
}

}  // namespace

const char* statistic_name(Statistic s) {
  switch (s) {
    case Statistic::kAdev:
      return "adev";
    case Statistic::kOadev:
      return "oadev";
    case Statistic::kMdev:
      return "mdev";
    case Statistic::kTdev:
      return "tdev";
    case Statistic::kHdev:
      return "hdev";
    case Statistic::kOhdev:
      return "ohdev";
  }
  return "?";
}

int difference_order(Statistic s) { return s == Statistic::kHdev || s == Statistic::kOhdev ? 3 : 2; }
bool is_overlapping(Statistic s) { return s != Statistic::kAdev && s != Statistic::kHdev; }
bool is_modified(Statistic s) { return s == Statistic::kMdev || s == Statistic::kTdev; }

std::vector<std::size_t> averaging_factors(std::size_t n_phase, Statistic s, const TauGridOptions& g) {
  const std::size_t top = max_factor(n_phase, s);
  std::vector<std::size_t> ms;
  if (top == 0) return ms;
  switch (g.grid) {
    case TauGrid::kAll:
      for (std::size_t m = 1; m <= top; ++m) ms.push_back(m);
      break;
    case TauGrid::kOctave:
      for (std::size_t m = 1; m <= top; m *= 2) ms.push_back(m);
      break;
    case TauGrid::kDecade:
      for (std::size_t d = 1; d <= top; d *= 10) {
        for (std::size_t k : {1u, 2u, 4u}) {
          if (d * k <= top) ms.push_back(d * k);
        }
      }
      break;
    case TauGrid::kLog: {
      if (g.per_decade < 1) throw std::invalid_argument("averaging_factors: per_decade must be >= 1");
      for (int i = 0;; ++i) {
        const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, static_cast<double>(i) / g.per_decade)));
        if (m > top) break;
        if (ms.empty() || m != ms.back()) ms.push_back(m);
      }
      break;
    }
  }
  return ms;
}

namespace {

// OADEV's small factors (those at `idx` in `ms`) in one blocked pass, the blocks split over the
// threads, each thread's partial sums added in thread order.
void small_factor_sums(const std::vector<double>& x, const std::vector<std::size_t>& ms,
                       const std::vector<std::size_t>& idx, int n_threads, std::vector<VarianceSum>& out) {
  std::vector<std::size_t> small_ms;
  for (std::size_t i : idx) small_ms.push_back(ms[i]);
  const std::size_t n = x.size();
  const std::size_t blocks = (n + kSharedBlock - 1) / kSharedBlock;
  std::vector<std::vector<long double>> partial(static_cast<std::size_t>(n_threads),
                                                std::vector<long double>(small_ms.size(), 0.0L));
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t) {
    const std::size_t b0 = blocks * static_cast<std::size_t>(t) / n_threads * kSharedBlock;
    const std::size_t b1 = blocks * static_cast<std::size_t>(t + 1) / n_threads * kSharedBlock;
    auto job = [&, t, b0, b1] { oadev_small_factors(x, small_ms, b0, b1, partial[static_cast<std::size_t>(t)]); };
    if (t + 1 < n_threads)
      pool.emplace_back(job);
    else
      job();
  }
  for (auto& th : pool) th.join();
  for (std::size_t j = 0; j < idx.size(); ++j) {
    VarianceSum& v = out[idx[j]];
    for (const auto& p : partial) v.sum += p[j];
    v.terms = x.size() >= 2 * small_ms[j] + 1 ? x.size() - 2 * small_ms[j] : 0;
  }
}

// variance_sums; given `writable` (x itself), the large OADEV factors on the fixed-point phase
// written over it.
ConsumedSums sums_of(const std::vector<double>& x, Statistic s, const std::vector<std::size_t>& ms, int threads,
                     const std::function<void(std::size_t, std::size_t)>& progress, std::vector<double>* writable) {
  ConsumedSums result;
  std::vector<VarianceSum>& out = result.sums;
  out.resize(ms.size());
  const int n_threads = std::max(1, threads);
  // OADEV's small factors together (the blocked pass, split over the threads by blocks); the
  // others one by one, split over the threads by factor.
  std::vector<std::size_t> small_idx, large_idx;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    (s == Statistic::kOadev && ms[i] <= kSmallFactor ? small_idx : large_idx).push_back(i);
  }
  std::size_t done = 0;
  if (!small_idx.empty()) {
    small_factor_sums(x, ms, small_idx, n_threads, out);
    done = small_idx.size();
    if (progress) progress(done, ms.size());
  }
  const std::size_t n = x.size();
  const std::optional<FixedPhase> fixed =
      writable && s == Statistic::kOadev && !large_idx.empty() ? fixed_point_over(*writable) : std::nullopt;
  std::vector<char> redo(ms.size(), 0);
  std::atomic<std::size_t> finished{done};
  std::mutex report;
  // The largest averaging factors first: they cost the same per term but balance the threads.
  parallel_for(large_idx.size(), n_threads, [&](std::size_t i, int) {
    const std::size_t idx = large_idx[large_idx.size() - 1 - i];
    if (!fixed) {
      out[idx] = one_sum(x, s, ms[idx]);
    } else if (n >= 2 * ms[idx] + 1) {
      const std::size_t K = n - 2 * ms[idx];
      const long double sum_q = folded_sum(fixed->q, K, ms[idx], fixed_second_difference_block);
      if (fixed_point_is_exact_enough(sum_q, K))
        out[idx] = VarianceSum{std::ldexp(sum_q, 2 * fixed->exponent), K};
      else
        redo[idx] = 1;
    }
    const std::size_t d = ++finished;
    if (progress) {
      const std::lock_guard<std::mutex> lock(report);
      progress(d, ms.size());
    }
  });
  for (std::size_t i = 0; i < ms.size(); ++i)
    if (redo[i]) result.redo.push_back(i);
  return result;
}

}  // namespace

std::vector<VarianceSum> variance_sums(const std::vector<double>& x, Statistic s, const std::vector<std::size_t>& ms,
                                       int threads, const std::function<void(std::size_t, std::size_t)>& progress) {
  return sums_of(x, s, ms, threads, progress, nullptr).sums;
}

ConsumedSums variance_sums_consuming(std::vector<double>& x, Statistic s, const std::vector<std::size_t>& ms,
                                     int threads, const std::function<void(std::size_t, std::size_t)>& progress) {
  return sums_of(x, s, ms, threads, progress, &x);
}

double deviation(const VarianceSum& v, Statistic s, std::size_t m, double tau0) {
  if (v.terms == 0) return 0.0;
  const long double tau = static_cast<long double>(m) * tau0;
  const long double mean = v.sum / static_cast<long double>(v.terms);
  switch (s) {
    case Statistic::kAdev:
    case Statistic::kOadev:
      return static_cast<double>(std::sqrt(mean / (2.0L * tau * tau)));
    case Statistic::kMdev:
      return static_cast<double>(std::sqrt(mean / (2.0L * m * m * tau * tau)));
    case Statistic::kTdev:
      return static_cast<double>(tau / std::sqrt(3.0L) * std::sqrt(mean / (2.0L * m * m * tau * tau)));
    case Statistic::kHdev:
    case Statistic::kOhdev:
      return static_cast<double>(std::sqrt(mean / (6.0L * tau * tau)));
  }
  return 0.0;
}

namespace {
// Neumaier (1974): a compensated running sum, as accurate as long double here and vectorizable.
struct CompensatedSum {
  double sum = 0.0, carry = 0.0;
  void add(double v) {
    const double t = sum + v;
    carry += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  double value() const { return sum + carry; }
};

// The phase is built in blocks of 4096 samples (the mean's sums and the runs of fill_block).
constexpr std::size_t kPhaseBlock = 4096;

// The mean of y[0, n), or sum_y / n when the sum is known. Blocks of 4096: a plain double sum
// inside a block (its rounding grows with 4096, not with N), the block totals carried in a
// compensated sum. One addition per sample, as safe as long double.
double mean_of(const double* y, std::size_t n, std::optional<double> sum_y) {
  CompensatedSum total;
  if (sum_y) total.add(*sum_y);
  for (std::size_t b = 0; b < n && !sum_y; b += kPhaseBlock) {
    const std::size_t e = std::min(n, b + kPhaseBlock);
    double part[8] = {};  // eight interleaved partial sums: the additions do not wait on one another
    std::size_t k = b;
    for (; k + 8 <= e; k += 8)
      for (std::size_t j = 0; j < 8; ++j) part[j] += y[k + j];
    double local = ((part[0] + part[1]) + (part[2] + part[3])) + ((part[4] + part[5]) + (part[6] + part[7]));
    for (; k < e; ++k) local += y[k];
    total.add(local);
  }
  return n ? total.value() / static_cast<double>(n) : 0.0;
}

}  // namespace

void phase_into(const double* y, std::size_t n, double scale, std::vector<double>& x, std::optional<double> sum_y,
                const std::function<void(const double*, std::size_t, double*)>& read) {
  constexpr std::size_t kBlock = kPhaseBlock;
  const double mean = mean_of(y, n, sum_y);
  reserve_with_huge_pages(x, n + 1);
  x.resize(n + 1);
  x[0] = 0.0;
  // Inside a block, eight runs of 512 are summed side by side (eight independent chains instead of
  // one, which waited on each addition's latency), then each run is shifted by the block's base and
  // the runs before it. `yb` holds the block's samples, `out` receives x_{b+1} ... x_{b+4096}.
  constexpr std::size_t kRuns = 8, kRun = kBlock / kRuns;
  CompensatedSum offset;
  auto fill_block = [&](const double* yb, double* out) {
    double run[kRuns] = {};
    for (std::size_t i = 0; i < kRun; ++i) {
      for (std::size_t j = 0; j < kRuns; ++j) {
        run[j] += (yb[j * kRun + i] - mean) * scale;
        out[j * kRun + i] = run[j];
      }
    }
    const double base = offset.value();
    double before = 0.0;
    for (std::size_t j = 0; j < kRuns; ++j) {
      const double shift = base + before;
      for (std::size_t i = 0; i < kRun; ++i) out[j * kRun + i] += shift;
      before += run[j];
    }
    offset.add(before);
  };
  const std::size_t whole_blocks = n / kBlock * kBlock;
  if (read) {
    // Pieces of 128 blocks (4 MB) copied by the reader into a buffer that stays in the cache.
    constexpr std::size_t kPiece = 128 * kBlock;
    std::vector<double> piece(std::min(kPiece, whole_blocks));
    for (std::size_t p = 0; p < whole_blocks; p += kPiece) {
      const std::size_t count = std::min(kPiece, whole_blocks - p);
      read(y + p, count, piece.data());
      for (std::size_t b = 0; b < count; b += kBlock) fill_block(piece.data() + b, x.data() + p + b + 1);
    }
  } else {
    for (std::size_t b = 0; b < whole_blocks; b += kBlock) fill_block(y + b, x.data() + b + 1);
  }
  const double base = offset.value();
  double local = 0.0;
  for (std::size_t k = whole_blocks; k < n; ++k) {
    local += (y[k] - mean) * scale;
    x[k + 1] = base + local;
  }
}

std::vector<double> phase_from_rate(const double* y, std::size_t n, double tau0) {
  std::vector<double> x;
  phase_into(y, n, tau0, x);
  return x;
}

}  // namespace inswb::calib
