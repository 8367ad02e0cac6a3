#pragma once
// Private: page 1 of the report (docs/report.md "The verdict page"): the unit, one verdict per
// stage, the key figures with their σ or bounds, and what needs attention. No hashes: they are in
// the appendix.
#include <string>
#include <vector>

#include "document.hpp"
#include "results.hpp"

namespace inswb::report::detail {

struct UnitInfo {
  std::string serial, name, profile, site, date;
};

/// One line of the stage table: "PASS", "MARGINAL", "FAIL" or "not run"; `why` says what decided it.
struct StageVerdict {
  std::string stage, verdict, why;
};

/// `serial`/`device`: what the user gave (--serial, --device), empty for the results' own.
UnitInfo unit_info(const Results& results, const std::string& serial, const std::string& device);
std::vector<StageVerdict> stage_verdicts(const Results& results);
/// Every MARGINAL or FAIL line and every warning the results carry, most severe first.
std::vector<std::string> attention(const Results& results, const std::vector<std::string>& missing);

void verdict_page(Document& doc, const Results& results, const UnitInfo& unit, const std::vector<std::string>& missing);

}  // namespace inswb::report::detail
