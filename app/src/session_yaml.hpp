#pragma once
// Private: a lab session file (docs/sessions.md) parsed strictly into the session the runner runs:
// one unit, its site, and for each stage the log(s) and their options as the command line of each
// stage, so that `inswb run` computes exactly what the single commands compute (same parsing,
// checks, messages and result files).
#include <filesystem>
#include <inswb/session/session.hpp>

namespace inswb::app::detail {

/// InputError file:line:column for anything but a valid session of schema 1. `out_dir` is where
/// the results go (the stages' -o, and the simulated logs' DIR/sim).
session::Session load_session(const std::filesystem::path& path, const std::filesystem::path& out_dir);

}  // namespace inswb::app::detail
