#pragma once
// Private: a lab session file (docs/sessions.md) parsed strictly into the session the runner runs:
// one unit, its site, and for each stage the log(s) and their options as the command line of each
// stage, so that `inswb run` computes exactly what the single commands compute (same parsing,
// checks, messages and result files).
#include <filesystem>
#include <inswb/session/session.hpp>
#include <optional>

namespace inswb::app::detail {

/// What one `inswb run` sets over its session file.
struct SessionOverrides {
  /// `--confidence`: the level of the allan stage (calib::kConfidenceLevels) instead of the file's
  /// `stages.allan.confidence`; on the stage's command line, so part of its fingerprint.
  std::optional<double> allan_confidence;
};

/// InputError file:line:column for anything but a valid session of schema 1. `out_dir` is where
/// the results go (the stages' -o, and the simulated logs' DIR/sim).
session::Session load_session(const std::filesystem::path& path, const std::filesystem::path& out_dir,
                              const SessionOverrides& overrides = {});

}  // namespace inswb::app::detail
