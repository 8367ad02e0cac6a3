#pragma once
// Private: the verdict page's figures (the unit's calibration, noise against the spec sheet,
// alignment, repeatability) and the facts about the unit that several pages name.
#include <string>

#include "document.hpp"
#include "results.hpp"
#include "verdict_page.hpp"

namespace inswb::report::detail {

/// A calibration whose residuals exceed ten times the noise (χ²/ν > 100) is MARGINAL (docs/report.md).
inline constexpr double kCalibrationChi2Limit = 100.0;

std::string site_of(const Results& r);     // from the stages' options: latitude, longitude, height
std::string profile_of(const Results& r);  // the profile's file stem, or "not recorded"
/// A spec line's verdict: its `verdict`, else (files before the MARGINAL word) its `pass`.
std::string spec_verdict(const nlohmann::json& line);
/// A spec line of noise.json as "measured [lo, hi] against the limit", in the units labs quote.
std::string spec_line_text(const nlohmann::json& line);
/// The held-out plateaus within 3σ of the model: PASS; beyond: FAIL; none held out: not judged.
StageVerdict thermal_verdict(const Results& r);
/// The key-figure tables of page 1.
void key_figures(Document& doc, const Results& r);

}  // namespace inswb::report::detail
