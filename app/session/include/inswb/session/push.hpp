#pragma once
// `inswb history push DIR... --db URL` and `inswb history migrate --db URL` (docs/history.md): the
// records a run folder kept because its history could not take them, written later, once.
#include <filesystem>
#include <inswb/session/history_store.hpp>
#include <iosfwd>

namespace inswb::session {

struct PushOutcome {
  int added = 0;      // records written now
  int already = 0;    // records the history held already (pushed before, or a lost answer): nothing added
  int elsewhere = 0;  // records that wait for another history (pushed nowhere: the user named another)
};

/// The records DIR/manifest.json keeps for `at`, written there oldest first, each marked recorded in
/// the manifest as it lands (the folder is locked meanwhile, as by `inswb run`). InputError naming
/// the manifest when DIR is no run folder; HistoryUnavailable when the history cannot take them
/// (what landed before stays marked, the rest waits).
PushOutcome push_unrecorded(const std::filesystem::path& dir, const HistoryLocation& at, std::ostream& out);

/// The schema of `at` created or migrated to kHistorySchemaVersion (by its owner: DDL); returns
/// the version it was at (0: no history there yet).
int migrate_history(const HistoryLocation& at);

}  // namespace inswb::session
