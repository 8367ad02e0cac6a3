#pragma once
// `inswb run`: the stages of a session in order, each skipped when nothing it depends on changed,
// blocked when a stage it reads failed, run otherwise; a manifest of what ran, the unit's history
// recorded, a JUnit file, one exit code for the session (docs/sessions.md).
#include <filesystem>
#include <functional>
#include <inswb/session/history_store.hpp>
#include <inswb/session/session.hpp>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace inswb::session {

/// Runs one `inswb` command line (the words after `inswb`) and returns its exit code. The CLI's
/// in-process runner in production, so that a session computes exactly what the single commands
/// compute; a fake in the runner's own tests. A command replaces a result file by renaming a new
/// one into place (as devices' AtomicFile does), never by writing into it: the runner keeps the old
/// result as a second link to put back when the stage fails.
using StageRunner = std::function<int(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err)>;

struct RunOptions {
  std::optional<Stage> only;    // run this stage alone
  std::optional<Stage> from;    // run this stage and the ones after it
  bool force = false;           // re-run selected stages even when nothing changed
  bool fail_on_spec = false;    // a failed spec check makes the session exit 4
  std::filesystem::path junit;  // empty: no JUnit file
  HistoryLocation history;      // the history (history_location())
  bool record_history = true;   // false: --no-db, the history is neither read nor written
};

/// InputError when `only` or `from` name a stage the session does not have, or both are given.
void check_selection(const RunOptions& options, const Session& session);

/// The session run into `dir` (created when missing, locked while the run lasts): the worst exit
/// code of its stages (worst_exit_code), or 4 with fail_on_spec when a spec line FAILs.
int run_session(const Session& session, const std::filesystem::path& dir, const RunOptions& options,
                const StageRunner& runner, std::ostream& out, std::ostream& err);

/// The code that speaks for several: an interruption over any failure, a failure over a failed
/// spec check (a higher code over a lower one), a failed spec check over success.
int worst_exit_code(const std::vector<int>& codes);

}  // namespace inswb::session
