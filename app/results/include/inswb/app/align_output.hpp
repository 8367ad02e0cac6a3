#pragma once
// alignment.json, alignment.csv and preprocessing.csv (DESIGN "alignment.json") and the
// console summary of `inswb align`.
#include <nlohmann/json.hpp>

#include <iosfwd>
#include <optional>
#include <string>

#include <inswb/align/static_alignment.hpp>

namespace inswb::app {

struct AlignmentReportInputs {
  const align::StaticAlignment& run;
  const align::AlignmentOptions& options;
};

nlohmann::json alignment_json(const AlignmentReportInputs& in);
std::string alignment_csv(const AlignmentReportInputs& in);
std::string preprocessing_csv(const align::AlignmentResult& r);
void print_alignment_summary(std::ostream& out, const AlignmentReportInputs& in);

}  // namespace inswb::app
