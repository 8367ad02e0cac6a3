#pragma once
// The session's verdicts as JUnit XML (one testcase per stage and per spec line), the
// format every CI system shows.
#include <filesystem>
#include <inswb/app/allan_output.hpp>
#include <inswb/session/stage.hpp>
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

/// The spec lines of a noise.json (none when the file is absent or has no spec_check).
std::vector<SpecRecord> spec_outcomes(const std::filesystem::path& noise_json);

/// Written atomically. A stage that failed (exit other than 0) is a <failure>, one that did not
/// run a <skipped>; a spec line that FAILs is a <failure>, a MARGINAL one passes and says so.
void write_junit(const std::filesystem::path& path, const std::string& serial, const std::vector<StageOutcome>& stages,
                 const std::vector<SpecRecord>& spec);

}  // namespace inswb::session
