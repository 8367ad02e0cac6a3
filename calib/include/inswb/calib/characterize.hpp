#pragma once
// `inswb allan`: Allan characterization of every axis present in a log (docs/allan.md).
#include <array>
#include <functional>
#include <inswb/calib/allan.hpp>
#include <inswb/calib/confidence.hpp>
#include <inswb/calib/noise_model.hpp>
#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/imu_log.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/options.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::calib {

struct AllanOptions {
  Statistic statistic = Statistic::kOadev;
  TauGridOptions grid;
  int threads = 2;
  double gap_factor = 1.5;         // Δt > factor · median splits the log into stretches
  std::optional<int> fixed_alpha;  // else identified per τ (lag-1 ACF)
  NoiseFitOptions fit;             // its `confidence` is replaced by the one below
  /// The two-sided level of every interval of the run: the points' χ² bounds, the fit's term
  /// bounds, the read-offs' and so the spec check's verdicts. One of kConfidenceLevels.
  double confidence = kOneSigma;
  std::vector<Term> required;  // terms that must be identifiable, else InsufficientDataError
  /// The channels to analyse (of those the log has); InputError when none is left.
  std::array<bool, kChannelCount> channels{true, true, true, true, true, true};
  /// Called with the fraction done (0..1); may throw to cancel.
  std::function<void(double)> progress;
};

/// The first invalid field (grid.per_decade 1..100, threads 1..64, fixed_alpha −2..2, gap_factor > 1,
/// confidence one of kConfidenceLevels).
Validation validate(const AllanOptions& options);

struct AxisResult {
  Channel channel = Channel::kGx;
  std::vector<AllanPoint> points;
  NoiseFit fit;
  ReadOffs read_offs;
  /// The IEEE 952 model does not describe the curve (reduced χ² above 10, as warm-up and
  /// temperature drift routinely give): the read-offs lead and the fit is secondary.
  bool model_rejected = false;
  std::optional<double> spectral_line_hz;  // a line far above the noise floor: periodic motion
};

struct Stretch {
  std::size_t begin = 0, end = 0;  // sample indices [begin, end)
};

/// Allan assumes a static log: the static/moving test of `inswb inspect` (docs/inspect.md,
/// "Static and moving", its default 1 s windows and thresholds) is run on every log, and a log
/// that moves is characterized over its rest stretches only, combined as across gaps.
struct MotionCheck {
  bool checked = false;          // false: shorter than two windows, or no gyro nor accelerometer
  double static_fraction = 1.0;  // of the test's windows
  std::size_t moving_stretches = 0;
  double rest_s = 0.0;  // the time at rest that was characterized (the whole log when static)
  struct Span {
    double t_begin_s = 0.0, t_end_s = 0.0;  // seconds from the first sample
  };
  std::vector<Span> moving;  // the stretches left out
};

struct DataCheck {
  double tau0_s = 0.0;
  double duration_s = 0.0;
  double tau_min_s = 0.0, tau_max_s = 0.0;  // the range computed (≥ 1 term)
  std::vector<Stretch> stretches;           // more than one: the log had gaps or moved, combined per stretch
  MotionCheck motion;
  std::optional<double> warmup_end_s;  // a transient at the start, seconds from the first sample
  std::vector<std::string> notes;      // for humans: what the recording can and cannot support
  std::vector<Channel> stuck;          // channels that never change (or whose deviation is zero): not fitted
};

struct AllanResult {
  Statistic statistic = Statistic::kOadev;
  double confidence = kOneSigma;  // the level of every bound in it
  double sample_rate_hz = 0.0;
  std::vector<AxisResult> axes;
  DataCheck check;
};

/// Rates (increments are divided by their interval; raw counts are refused) of every present axis.
/// A stuck channel (one value throughout, or a zero deviation at most τ) is listed in
/// `check.stuck` and left out of `axes`. A log that moves (MotionCheck) is characterized over its
/// rest stretches. Throws InsufficientDataError for a log too short to give three τ values, for
/// one whose rest cannot give two decades of τ (τ0 … 100 τ0) with an EDF of 10 at 100 τ0, when
/// every channel is stuck, or when a required term is not identifiable (the message says how long
/// to record).
AllanResult characterize_noise(const LogView& log, const AllanOptions& options, const std::string& source = "");
AllanResult characterize_noise(const ImuLog& log, const AllanOptions& options);

/// What the headline says of a term: the fit, or (model rejected) the value read off the curve
/// with the χ² bounds of the point it was read from; both at the run's level.
struct Headline {
  double value = 0.0, lo = 0.0, hi = 0.0;
  bool identifiable = false;
  std::string source = "IEEE 952 fit";
};
Headline headline(const AxisResult& axis, Term term);

enum class SpecVerdict { kPass, kMarginal, kFail };
const char* spec_verdict_name(SpecVerdict v);  // "PASS", "MARGINAL", "FAIL"

struct SpecLine {
  std::string axis;  // "gyro_x" …
  Term term = kWhite;
  double measured = 0.0;  // SI
  double lo = 0.0;        // two-sided bounds of the measurement at `confidence`
  double measured_hi = 0.0;
  double limit = 0.0;             // SI, from the profile
  double confidence = kOneSigma;  // the level of the bounds, and so of the verdict
  SpecVerdict verdict = SpecVerdict::kFail;
  bool pass = false;  // verdict == kPass
  bool identifiable = false;
  std::string source;  // "IEEE 952 fit", or the read-off and the τ it was read at
  /// limit / measured − 1: how far inside (> 0) or beyond (< 0) the limit; 0 without a limit.
  double margin() const;
};
/// Per axis and term with a limit in the spec sheet (white, bias instability, random walk), at
/// the result's level (AllanResult::confidence). PASS: the upper bound is within the limit; FAIL:
/// the lower bound is beyond it; MARGINAL: the limit lies within the bounds (or above a term that is
/// only bounded from above). Where the model is rejected, the values read off the curve are
/// checked (B ≤ σ_min / 0.664 always).
std::vector<SpecLine> spec_check(const AllanResult& result, const NoiseSpec& spec);

/// "gyro_x", ..., "accel_z".
std::string axis_name(Channel c);

/// Per triad, the figures a navigation filter takes (Kalibr's imu.yaml, the alignment's EKF): the
/// largest over the triad's axes, a term the log could not resolve entering through its upper
/// bound (conservative), flagged as such.
struct TriadFilterNoise {
  bool present = false;
  double white = 0.0, random_walk = 0.0;
  bool white_bounded = false, random_walk_bounded = false;  // an upper bound, not a measurement
};
struct FilterNoise {
  TriadFilterNoise gyro, accel;
};
FilterNoise filter_noise(const AllanResult& result);

}  // namespace inswb::calib
