#pragma once
// The static alignment of the paper end to end (§2.3–2.4; docs/alignment.md): 3σ outliers, sinc
// low-pass, disturbance check, coarse alignment (analytic with the automatic stop, or inertial-frame
// on a disturbed base), then the 21-state EKF from the coarse stop to the end of the log.
#include <array>
#include <inswb/align/coarse.hpp>
#include <inswb/align/disturbance.hpp>
#include <inswb/align/fine.hpp>
#include <inswb/align/inertial_coarse.hpp>
#include <inswb/align/preprocess.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::align {

enum class CoarseMethod { kAuto, kAnalytic, kInertial };

/// How far the 1 s means of f may turn on a disturbed base that is levelled from its mean f
/// (gyros that cannot find north): sway of a few tenths of a degree averages out, a unit turned by
/// hand does not (a real MPU-9150 log: 30–90°).
inline constexpr double kMaxLevelWanderRad = 2.0 * 3.14159265358979323846 / 180.0;

enum class OutlierRule { kAuto, kGlobal, kLocal, kNone };

struct AlignmentOptions {
  bool remove_outliers = true;
  OutlierOptions outliers;
  /// kAuto: the paper's global rule on a quiet base, none on a disturbed one: there the inertial-
  /// frame method integrates the rotation, and replacing real motion by interpolation corrupts it
  /// (PSINS vehicle log: the global rule replaces 4.6 % of the values and turns the heading by up
  /// to 27°, the running-median rule 2 % and 3.7°; docs/alignment.md).
  OutlierRule outlier_rule = OutlierRule::kAuto;
  /// The sinc low-pass [Hz]; 0: none. Unset: 5 Hz, or 0.4 × the Nyquist rate where 5 Hz is above
  /// it (a 10 Hz log gets 2 Hz, a 1 Hz log 0.2 Hz; a cutoff the user gives is never moved).
  std::optional<double> cutoff_hz;
  /// Taps of the sinc, odd. Unset: about one second of samples (601 at 600 Hz), at least 31, so
  /// that the filter's reach and the samples trimmed at the ends are the same time at every rate.
  std::optional<std::size_t> taps;
  Window window = Window::kBlackman;
  CoarseMethod method = CoarseMethod::kAuto;
  CoarseOptions coarse;
  /// i0 averaging when the coarse stage has no fixed duration; 0: 90 % of the log (the i0 fit is
  /// the better estimator on a swaying base, the EKF then refines and gives the biases and σ).
  double inertial_duration_s = 0.0;
  double disturbance_factor = 5.0;
  FineOptions fine;
  double fine_duration_s = 0.0;      // > 0: stop the EKF this long after the coarse stop
  std::size_t trace_points = 20000;  // rows of the preprocessing trace (decimated for plotting)
};

/// The signals of the paper's Figs. 6–9, decimated: every `step`-th sample.
struct PreprocessTrace {
  std::vector<double> t_s;
  std::array<std::vector<double>, kChannelCount> raw, cleaned, lowpassed;
};

struct AlignmentResult {
  OutlierResult outliers;
  OutlierRule outlier_rule = OutlierRule::kGlobal;  // the one applied
  PreprocessTrace trace;
  std::optional<DisturbanceReport> disturbance;  // judged when the model has noise densities
  CoarseMethod method = CoarseMethod::kAnalytic;
  CoarseRun coarse;  // always run: its history is the paper's Fig. 11
  std::optional<InertialCoarseSolution> inertial;
  CoarseSolution coarse_used;    // what the fine stage started from
  double coarse_end_s = 0.0;     // time of the last sample the coarse stage used
  double cutoff_hz = 0.0;        // the low-pass applied (0: none) ...
  std::size_t taps = 0;          // ... and its length
  std::string filter_note;       // why, when the cutoff or taps followed the rate
  DataGyroBias gyro_bias_start;  // what the coarse means said of the gyro bias
  FineModel model_used;          // the model the EKF ran with (the data's gyro bias σ)
  FineResult fine;
};

const char* method_name(CoarseMethod m);

/// `log`: rates, both triads, calibration applied. Throws std::invalid_argument when the log is too
/// short for the coarse stage plus one fine update, or the coarse stage leaves nothing to the EKF.
AlignmentResult align_static(ImuLog log, const SiteReference& site, const FineModel& model,
                             const AlignmentOptions& options = {});

}  // namespace inswb::align
