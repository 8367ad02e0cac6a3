#pragma once
// Private: alignment.json, alignment.csv and preprocessing.csv (DESIGN "alignment.json") and the
// console summary of `inswb align`.
#include <nlohmann/json.hpp>

#include <iosfwd>
#include <optional>
#include <string>

#include <inswb/align/evaluation.hpp>
#include <inswb/align/feasibility.hpp>
#include <inswb/align/pipeline.hpp>

namespace inswb::app::detail {

struct ReferenceEvaluation {
  align::AttitudeErrors coarse, fine;
  EulerZyx final_error;              // estimate − reference at the last fine epoch, wrapped
  std::vector<EulerZyx> coarse_errors, fine_errors;  // per history row, NaN outside the reference
};

/// Errors of the coarse and fine histories against the reference (times in the log's clock).
ReferenceEvaluation evaluate(const align::AlignmentResult& r, double t0_s, const ReferenceAttitude& ref);

struct AlignmentReportInputs {
  const align::AlignmentResult& result;
  const align::AlignmentOptions& options;
  const align::Feasibility& coarse_prediction;  // at the coarse history's times
  const align::Feasibility& final_prediction;   // one time: the whole log
  bool heading_observable = true;
  std::optional<ReferenceEvaluation> reference;
  std::string model_sources;
};

nlohmann::json alignment_json(const AlignmentReportInputs& in);
std::string alignment_csv(const AlignmentReportInputs& in);
std::string preprocessing_csv(const align::AlignmentResult& r);
void print_alignment_summary(std::ostream& out, const AlignmentReportInputs& in);

}  // namespace inswb::app::detail
