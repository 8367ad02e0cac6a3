#pragma once
// Alignment accuracy against a reference (the paper's Tables 6–8; DESIGN "errors_vs_reference").
#include <inswb/devices/frames.hpp>
#include <inswb/devices/reference_io.hpp>
#include <optional>
#include <vector>

namespace inswb::align {

struct AngleStats {
  double mean_rad = 0.0;
  double max_rad = 0.0;  // the signed error of largest magnitude (as the paper's Table 6 prints it)
  double std_rad = 0.0;
  double rmse_rad = 0.0;  // √(mean² + std²): a constant mounting offset shows as the mean
};

struct AttitudeErrors {
  AngleStats roll, pitch, yaw;
  std::size_t samples = 0;
};

/// The reference at time t: interpolated linearly (yaw and roll by their wrapped difference), the
/// single row of a constant reference, or nothing outside the reference's time span.
std::optional<EulerZyx> reference_at(const ReferenceAttitude& reference, double t_s);

/// Errors estimate − reference (wrapped to (−π, π]) at the estimate's times; the reference is
/// interpolated linearly (yaw across ±π by its wrapped difference), or constant when it has one
/// row. Estimates outside the reference's time span are skipped. Times in the reference's clock.
AttitudeErrors evaluate_attitude(const std::vector<double>& t_s, const std::vector<EulerZyx>& estimate,
                                 const ReferenceAttitude& reference);

struct AlignmentResult;

/// The coarse and fine histories of an alignment against a reference.
struct ReferenceEvaluation {
  AttitudeErrors coarse, fine;
  EulerZyx final_error;                              // estimate − reference at the last fine epoch, wrapped
  std::vector<EulerZyx> coarse_errors, fine_errors;  // per history row, NaN outside the reference
};
/// `t0_s`: the log's first time stamp in the reference's clock [s].
ReferenceEvaluation evaluate(const AlignmentResult& result, double t0_s, const ReferenceAttitude& reference);

}  // namespace inswb::align
