#include <algorithm>
#include <cmath>
#include <complex>
#include <inswb/align/preprocess.hpp>
#include <inswb/devices/parallel.hpp>
#include <inswb/devices/rank_select.hpp>
#include <inswb/devices/units.hpp>
#include <optional>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

#include "median_network.hpp"

namespace inswb::align {
namespace {

using units::kPi;

// The sorted contents of a sliding window, as order-preserving keys (a total order, NaN too). A
// step replaces the value leaving by the one entering with counts and selects over the whole
// window and no branch on the data: on noise a binary search and an insertion shift mispredict
// about every other comparison (measured at 11 samples on one core: 39 ns a step, 27 ns for this).
class SortedWindow {
 public:
  explicit SortedWindow(std::size_t capacity) : v_(capacity), u_(capacity) {}
  void insert(double x) {
    const std::uint64_t k = ordered_key(x);
    const std::size_t q = count_at_most(v_.data(), size_, k);
    std::copy_backward(v_.begin() + static_cast<std::ptrdiff_t>(q), v_.begin() + static_cast<std::ptrdiff_t>(size_),
                       v_.begin() + static_cast<std::ptrdiff_t>(size_ + 1));
    v_[q] = k;
    ++size_;
  }
  void erase(double x) {
    const std::size_t p = count_below(v_.data(), size_, ordered_key(x));  // its first copy
    std::copy(v_.begin() + static_cast<std::ptrdiff_t>(p + 1), v_.begin() + static_cast<std::ptrdiff_t>(size_),
              v_.begin() + static_cast<std::ptrdiff_t>(p));
    --size_;
  }
  void replace(double out, double in) {
    const std::size_t n = size_, p = count_below(v_.data(), n, ordered_key(out));
    for (std::size_t i = 0; i + 1 < n; ++i) u_[i] = i >= p ? v_[i + 1] : v_[i];  // out removed
    const std::uint64_t k = ordered_key(in);
    const std::size_t q = count_at_most(u_.data(), n - 1, k);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t before = u_[i == 0 ? 0 : i - 1], here = u_[i + 1 < n ? i : 0];
      v_[i] = i < q ? here : (i == q ? k : before);
    }
  }
  double median() const { return from_ordered_key(v_[size_ / 2]); }  // rank size/2, as nth_element gives it

 private:
  static std::size_t count_below(const std::uint64_t* v, std::size_t n, std::uint64_t k) {
    std::size_t c = 0;
    for (std::size_t i = 0; i < n; ++i) c += v[i] < k;
    return c;
  }
  static std::size_t count_at_most(const std::uint64_t* v, std::size_t n, std::uint64_t k) {
    std::size_t c = 0;
    for (std::size_t i = 0; i < n; ++i) c += v[i] <= k;
    return c;
  }
  std::vector<std::uint64_t> v_, u_;
  std::size_t size_ = 0;
};

// dev[k] = |y[k] − the median of the 2h + 1 samples centred on k| (shrunk at the ends), for k in
// [begin, end), one sliding window.
void sliding_median_deviation(const std::vector<double>& y, std::size_t h, std::size_t begin, std::size_t end,
                              double* dev) {
  if (begin >= end) return;
  const std::size_t n = y.size();
  SortedWindow w(2 * h + 1);
  for (std::size_t i = begin >= h ? begin - h : 0; i < std::min(n, begin + h + 1); ++i) w.insert(y[i]);
  for (std::size_t k = begin; k < end; ++k) {
    dev[k] = std::abs(y[k] - w.median());
    const bool enters = k + h + 1 < n, leaves = k >= h;
    if (enters && leaves) {
      w.replace(y[k - h], y[k + h + 1]);
    } else if (enters) {
      w.insert(y[k + h + 1]);
    } else if (leaves) {
      w.erase(y[k - h]);
    }
  }
}

// The same for the `window` (h = window / 2) of the running-median rule: the centres whose window
// lies inside the log go through the sorting network eight at a time (measured on 11 samples:
// 27 ns a centre on the sliding window, ~3 ns here), the rest through the sliding window.
void running_median_deviation(const std::vector<double>& y, std::size_t window, std::size_t begin, std::size_t end,
                              double* dev) {
  const std::size_t h = window / 2, n = y.size();
  std::size_t k = begin;
  const std::size_t inner_begin = std::max(begin, h), inner_end = std::min(end, n > h ? n - h : 0);
  if (2 * h + 1 <= detail::kMaxNetworkWindow && inner_begin < inner_end) {
    sliding_median_deviation(y, h, begin, inner_begin, dev);  // the shrunk windows at the log's start
    k = detail::median_deviation_network(y.data(), 2 * h + 1, inner_begin, inner_end, dev);
  }
  sliding_median_deviation(y, h, k, end, dev);
}

// Flags the deviations above k·σ, σ the RMS of those within 10 robust σ, in index order.
template <class Deviation>
std::vector<bool> flag_deviations(std::size_t n, const Deviation& dev, double k_sigma) {
  std::vector<bool> bad(n, false);
  // σ is the paper's standard deviation, taken over the samples within 10 robust σ (1.4826·MAD)
  // of the centre: gross spikes cannot inflate it, and a signal that is not Gaussian (engine
  // vibration) keeps its true spread, where 3·1.4826·MAD alone would trim the peaks of a
  // sinusoid and bias the mean (measured: 0.25° of roll under 25 Hz vibration).
  const double robust = 1.4826 * median_of(n, dev);
  if (!(robust > 0.0)) return bad;  // constant or noise-free: nothing stands out
  double sum2 = 0.0;
  std::size_t used = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = dev(k);
    if (d > 10.0 * robust) continue;
    sum2 += d * d;
    ++used;
  }
  const double limit = k_sigma * std::sqrt(sum2 / static_cast<double>(used));
  for (std::size_t k = 0; k < n; ++k) bad[k] = dev(k) > limit;
  return bad;
}

}  // namespace

std::vector<bool> outlier_flags(const std::vector<double>& y, const OutlierOptions& o, std::vector<double>& scratch) {
  const std::size_t n = y.size();
  if (n < 3) return std::vector<bool>(n, false);
  if (o.local_window == 0) {
    // The global rule needs no copy: both medians are selected from values computed on the fly.
    const double med = median_of(n, [&y](std::size_t k) { return y[k]; });
    return flag_deviations(
        n, [&y, med](std::size_t k) { return std::abs(y[k] - med); }, o.k_sigma);
  }
  scratch.resize(n);
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  parallel_for((n + kChunk - 1) / kChunk, hardware_threads(), [&](std::size_t i, int) {
    running_median_deviation(y, o.local_window, i * kChunk, std::min(n, (i + 1) * kChunk), scratch.data());
  });
  return flag_deviations(
      n, [&scratch](std::size_t k) { return scratch[k]; }, o.k_sigma);
}

CleanedReader::CleanedReader(const std::vector<double>& y, const std::vector<bool>& bad) : y_(y), bad_(bad) {}

double CleanedReader::operator()(std::size_t i) {
  if (!bad_[i]) return y_[i];
  if (i < run_begin_ || i >= run_end_) {  // entering a new run of flagged samples
    run_begin_ = i;
    run_end_ = i;
    while (run_begin_ > 0 && bad_[run_begin_ - 1]) --run_begin_;
    while (run_end_ < y_.size() && bad_[run_end_]) ++run_end_;
  }
  const std::size_t k = run_begin_, e = run_end_;
  const bool has_left = k > 0, has_right = e < y_.size();
  if (has_left && has_right) {
    const double u = static_cast<double>(i - k + 1) / static_cast<double>(e - k + 1);
    return y_[k - 1] + u * (y_[e] - y_[k - 1]);
  }
  return has_left ? y_[k - 1] : (has_right ? y_[e] : y_[i]);
}

OutlierResult remove_outliers(ImuLog& log, const OutlierOptions& o) {
  OutlierResult r;
  std::vector<bool> any(log.size(), false);
  // The global rule needs no scratch, so its channels are flagged side by side; the running-
  // median rule keeps one deviation per sample, so it takes one channel at a time (its passes
  // are shared out within the channel instead).
  std::array<std::vector<bool>, kChannelCount> flags;
  std::vector<double> scratch;
  parallel_for(kChannelCount, o.local_window == 0 ? hardware_threads() : 1, [&](std::size_t c, int) {
    if (log.channel[c].size() >= 3) flags[c] = outlier_flags(log.channel[c], o, scratch);
  });
  for (int c = 0; c < kChannelCount; ++c) {
    auto& y = log.channel[c];
    if (y.size() < 3) continue;
    const std::vector<bool> bad = std::move(flags[c]);
    CleanedReader cleaned(y, bad);
    // In place: a replacement reads only the good neighbours of its run, which stay as they are.
    for (std::size_t k = 0; k < y.size(); ++k) {
      if (!bad[k]) continue;
      y[k] = cleaned(k);
      any[k] = true;
      ++r.removed[c];
    }
  }
  for (std::size_t k = 0; k < any.size(); ++k) {
    if (any[k]) r.samples.push_back(k);
  }
  return r;
}

std::vector<double> sinc_lowpass(double cutoff_hz, double rate_hz, std::size_t taps, Window window) {
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * rate_hz))
    throw std::invalid_argument("sinc_lowpass: need 0 < cutoff < rate/2");
  if (taps < 3) throw std::invalid_argument("sinc_lowpass: at least 3 taps");
  if (taps % 2 == 0) ++taps;              // odd: a centre tap, exactly symmetric
  const double fc = cutoff_hz / rate_hz;  // cycles per sample
  const auto half = static_cast<long>(taps / 2);
  std::vector<double> h(taps);
  // One half computed, the other mirrored: exactly symmetric taps, exactly zero phase.
  for (long i = 0; i <= half; ++i) {
    const double x = static_cast<double>(i);
    const double ideal =
        i == 0 ? 2.0 * fc : std::sin(2.0 * kPi * fc * x) / (kPi * x);  // ideal low-pass impulse response
    const double u = 2.0 * kPi * static_cast<double>(i + half) / static_cast<double>(taps - 1);
    const double w =
        window == Window::kHamming ? 0.54 - 0.46 * std::cos(u) : 0.42 - 0.5 * std::cos(u) + 0.08 * std::cos(2.0 * u);
    h[static_cast<std::size_t>(half + i)] = h[static_cast<std::size_t>(half - i)] = ideal * w;
  }
  double sum = 0.0;
  for (double v : h) sum += v;
  for (double& v : h) v /= sum;  // unit DC gain: a long mean passes unchanged
  return h;
}

namespace {

// The original sample j of an n-sample channel reflected about its ends (j may lie up to
// n − 1 beyond them).
std::size_t reflect(long j, long n) {
  while (j < 0 || j >= n) j = j < 0 ? -j : 2 * (n - 1) - j;
  return static_cast<std::size_t>(j);
}

// Σ_t h_t x_{k−half+t} for the `count` outputs of a padded input x (size count + 2·half), in the
// order the direct form always took: centre first, then each symmetric pair shares a product.
void convolve_direct(const double* x, std::size_t count, const std::vector<double>& h, double* out) {
  const std::size_t half = h.size() / 2;
  for (std::size_t k = 0; k < count; ++k) {
    const double* c = x + k + half;
    double s = h[half] * c[0];
    for (std::size_t i = 1; i <= half; ++i) s += h[half + i] * (c[-static_cast<std::ptrdiff_t>(i)] + c[i]);
    out[k] = s;
  }
}

// Overlap-save (Oppenheim & Schafer, Discrete-Time Signal Processing, §8.7.3): the circular
// convolution of a padded block with the taps equals the linear one past the first taps − 1
// outputs, and with symmetric taps the convolution is the centred correlation above.
class FftConvolver {
 public:
  FftConvolver(const std::vector<double>& h, std::size_t nfft) : in_(nfft, 0.0), out_(nfft) {
    fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    std::vector<double> padded(nfft, 0.0);
    std::copy(h.begin(), h.end(), padded.begin());
    fft_.fwd(taps_, padded);
  }
  // x: count + taps − 1 inputs; out: count outputs, count + taps − 1 ≤ nfft.
  void run(const double* x, std::size_t count, std::size_t taps, double* out) {
    std::copy(x, x + count + taps - 1, in_.begin());
    std::fill(in_.begin() + static_cast<std::ptrdiff_t>(count + taps - 1), in_.end(), 0.0);
    fft_.fwd(spectrum_, in_);
    for (std::size_t i = 0; i < spectrum_.size(); ++i) spectrum_[i] *= taps_[i];
    fft_.inv(out_, spectrum_);
    std::copy(out_.begin() + static_cast<std::ptrdiff_t>(taps - 1),
              out_.begin() + static_cast<std::ptrdiff_t>(taps - 1 + count), out);
  }

 private:
  Eigen::FFT<double> fft_;
  std::vector<std::complex<double>> taps_, spectrum_;
  std::vector<double> in_, out_;
};

constexpr std::size_t kFftMinTaps = 65;  // below, the direct form is as fast

}  // namespace

void filter_zero_phase(std::vector<double>& y, const std::vector<double>& h) {
  const std::size_t n = y.size();
  if (n < 2) return;  // nothing to smooth (and no end to reflect about)
  const std::size_t half = h.size() / 2;
  const auto N = static_cast<long>(n);
  if (n <= 2 * half + 1) {  // short: reflected more than once, padded whole
    std::vector<double> p(n + 2 * half);
    for (std::size_t j = 0; j < p.size(); ++j) p[j] = y[reflect(static_cast<long>(j) - static_cast<long>(half), N)];
    convolve_direct(p.data(), n, h, y.data());
    return;
  }
  // In place, one block at a time: block b's input reaches `half` samples back into block b − 1,
  // already overwritten, so those are kept as they were in `tail`; the reflection at the far end
  // reads no further back (n > 2·half + 1). Memory: a few blocks, not a copy of the channel.
  std::size_t nfft = 1;
  while (nfft < 8 * h.size()) nfft *= 2;
  const bool fft = h.size() >= kFftMinTaps;
  const std::size_t block = fft ? nfft - 2 * half : std::max<std::size_t>(4096, 2 * half);
  std::optional<FftConvolver> conv;
  if (fft) conv.emplace(h, nfft);
  std::vector<double> x(block + 2 * half), out(block), tail(half);
  for (std::size_t b = 0; b < n; b += block) {
    const std::size_t count = std::min(block, n - b);
    for (std::size_t p = 0; p < count + 2 * half; ++p) {
      const std::size_t k = reflect(static_cast<long>(b + p) - static_cast<long>(half), N);
      x[p] = k < b ? tail[k + half - b] : y[k];
    }
    if (fft) {
      conv->run(x.data(), count, h.size(), out.data());
    } else {
      convolve_direct(x.data(), count, h, out.data());
    }
    std::copy(y.begin() + static_cast<std::ptrdiff_t>(b + count - half),
              y.begin() + static_cast<std::ptrdiff_t>(b + count), tail.begin());
    std::copy(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(count),
              y.begin() + static_cast<std::ptrdiff_t>(b));
  }
}

}  // namespace inswb::align
