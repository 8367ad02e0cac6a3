#pragma once
// The session's verdicts as JUnit XML (one testcase per stage and per spec line), the
// format every CI system shows.
#include <filesystem>
#include <inswb/app/allan_output.hpp>
#include <inswb/session/stage.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::session {

using app::SpecRecord;

struct StageOutcome {
  Stage stage = Stage::kAccel;
  int code = 0;         // the stage's exit code
  std::string message;  // its stderr, or why it did not run
  double seconds = 0.0;
  enum class Kind { kRan, kUnchanged, kBlocked, kNotSelected } kind = Kind::kRan;
};

/// The spec lines of a noise.json and the level of its bounds (docs/allan.md "Confidence of the
/// verdict"): no lines when the file has no spec_check, nothing at all when it is absent.
struct SpecOutcomes {
  std::optional<double> confidence;  // the file's "confidence"
  std::vector<SpecRecord> lines;
};
SpecOutcomes spec_outcomes(const std::filesystem::path& noise_json);

/// Written atomically. A stage that failed (exit other than 0) is a <failure>, one that did not
/// run a <skipped>; a spec line that FAILs is a <failure>, a MARGINAL one passes and says so, each
/// naming the level of its verdict. The level is the testsuite's property "confidence" (absent
/// when the session has no noise.json).
void write_junit(const std::filesystem::path& path, const std::string& serial, const std::vector<StageOutcome>& stages,
                 const SpecOutcomes& spec);

}  // namespace inswb::session
