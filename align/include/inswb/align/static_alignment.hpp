#pragma once
// The alignment stage as one call (docs/alignment.md): a log as read, the site, what the earlier
// stages produced (calibrations, noise figures) and the options in; the attitude, its σ, the
// predicted limits and, with a reference, the errors out. `inswb align` and `inswb run` both call
// this and nothing else of align/.
#include <inswb/align/evaluation.hpp>
#include <inswb/align/feasibility.hpp>
#include <inswb/align/model.hpp>
#include <inswb/align/pipeline.hpp>
#include <inswb/devices/options.hpp>
#include <inswb/devices/reference_io.hpp>
#include <inswb/devices/site.hpp>
#include <optional>
#include <string>

namespace inswb::align {

struct StaticAlignmentInputs {
  /// The unit's noise, profile and calibrations; the calibrations are applied to the log first,
  /// a triad still in counts goes through the profile's nominal.
  NoiseDescription noise;
  std::optional<ReferenceAttitude> reference;
  /// Give a heading (flagged heading_observable: false, with its true, large σ) even where the
  /// feasibility says it is not observable; otherwise the result carries the levelling alone.
  bool force_heading = false;
};

/// kLevelled: roll and pitch with their σ, the heading not observable (`message` says why);
/// kDiverged: the fine stage failed its own consistency test (`message` names what failed) and
/// its attitude is no result.
enum class AlignmentStatus { kOk, kLevelled, kDiverged };

/// The σ of a heading known to lie anywhere on the circle (uniform): 180°/√3.
inline constexpr double kUniformHeadingSigmaRad = 3.14159265358979323846 / 1.7320508075688772;

struct StaticAlignment {
  AlignmentStatus status = AlignmentStatus::kOk;
  std::string message;  // why, when not kOk
  SourcedFineModel model;
  Feasibility final_prediction;   // one time: the whole log, with the model the EKF ran with
  Feasibility coarse_prediction;  // at the coarse history's times
  bool heading_observable = true;
  bool heading_forced = false;  // a heading given although not observable (--force-heading)
  /// The reported 1σ of roll, pitch and yaw: the EKF's, the heading never below the predicted
  /// floor and, when forced, at least the floor (at most the uniform circle's σ).
  Eigen::Vector3d sigma_rad = Eigen::Vector3d::Zero();
  AlignmentResult result;
  std::optional<ReferenceEvaluation> evaluation;
  bool ok() const { return status != AlignmentStatus::kDiverged; }
};

/// The first invalid field of the options (docs/cli.md gives the CLI names).
Validation validate(const AlignmentOptions& options);

/// `log`: both triads as read (rates, increments or counts). InputError for a log without both
/// triads, calibrations or a profile that do not fit it, or a reference that does not overlap
/// the log; InsufficientDataError when the log is too short for the stages. Levelling is always
/// answered: a heading the data cannot determine gives kLevelled, a filter that fails its
/// consistency test kDiverged.
StaticAlignment align_static(ImuLog log, const SiteReference& site, const StaticAlignmentInputs& inputs,
                             const AlignmentOptions& options);

}  // namespace inswb::align
