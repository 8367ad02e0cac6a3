#pragma once
// Preprocessing of the alignment window (paper §2.3; docs/alignment.md): 3σ outlier removal and a
// windowed-sinc low-pass.
#include <array>
#include <cstddef>
#include <inswb/devices/imu_log.hpp>
#include <vector>

namespace inswb::align {

struct OutlierOptions {
  double k_sigma = 3.0;  // the paper's three standard deviations
  /// 0: deviations from the median of the whole window (the paper's rule). > 0: deviations from a
  /// running median of this many samples, so that real motion of a disturbed base (sway, people
  /// moving), which is smooth at the sampling rate, is kept and only spikes go: the global rule
  /// removed 4.6 % of the PSINS vehicle log and turned the inertial-frame heading by up to 27°.
  std::size_t local_window = 0;
};

struct OutlierResult {
  std::array<std::size_t, kChannelCount> removed{};  // per channel
  std::vector<std::size_t> samples;                  // indices with any channel replaced
};

/// Per channel: samples farther than k·σ from the median (or the running median) are outliers,
/// with σ the RMS deviation of the samples within 10·1.4826·MAD, so that gross outliers cannot
/// inflate their own threshold while a non-Gaussian real signal (vibration) keeps its spread.
/// A zero spread (noise-free or constant data) removes nothing. Removed samples are
/// replaced by linear interpolation between their good neighbours, so sampling stays uniform.
/// Works in place: the medians are selected without a copy, and the running-median rule keeps
/// one double per sample of scratch for one channel at a time.
OutlierResult remove_outliers(ImuLog& log, const OutlierOptions& options = {});

/// The samples of one channel that remove_outliers replaces, the channel left as it is. `scratch`
/// (reused between calls) holds the running-median rule's deviations; the global rule needs none.
std::vector<bool> outlier_flags(const std::vector<double>& y, const OutlierOptions& options,
                                std::vector<double>& scratch);

/// A channel as remove_outliers leaves it, read sample by sample without changing it: a flagged
/// sample is interpolated between the good neighbours of its run (the nearest one at an end).
/// Read in increasing index (any subset): each run of flagged samples is measured once.
class CleanedReader {
 public:
  CleanedReader(const std::vector<double>& y, const std::vector<bool>& bad);
  double operator()(std::size_t k);

 private:
  const std::vector<double>& y_;
  const std::vector<bool>& bad_;
  std::size_t run_begin_ = 0, run_end_ = 0;
};

enum class Window { kHamming, kBlackman };

/// Windowed-sinc low-pass taps (odd length, symmetric), normalized to unit DC gain.
/// Throws std::invalid_argument unless 0 < cutoff < rate/2 and taps ≥ 3.
std::vector<double> sinc_lowpass(double cutoff_hz, double rate_hz, std::size_t taps, Window window = Window::kBlackman);

/// Applies symmetric taps centred on each sample (zero phase), the ends reflected. In place, one
/// block at a time; from 65 taps on by FFT overlap-save (Eigen's FFT), a 601-tap filter at
/// about 30× the speed of the direct form and equal to it within a few ulps of the signal.
void filter_zero_phase(std::vector<double>& y, const std::vector<double>& taps);

}  // namespace inswb::align
