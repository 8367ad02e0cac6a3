#pragma once
// Private: what of a session run the history records, and the records a folder keeps when the
// history cannot take them (docs/history.md "When the server is not there").
#include <filesystem>
#include <inswb/session/history_store.hpp>
#include <inswb/session/junit.hpp>
#include <inswb/session/manifest.hpp>
#include <inswb/session/session.hpp>
#include <iosfwd>
#include <vector>

namespace inswb::session::detail {

/// A string as the manifest keeps it (and the history stores it): bytes that are not UTF-8
/// replaced by U+FFFD, so that a record sent now and one pushed later from the manifest agree.
std::string as_kept(const std::string& s);

/// The manifest's key of a history: a SQLite file's absolute path, a server as shown (no password).
std::string history_key(const HistoryLocation& at);

/// One history record per run whose results differ from the last ones recorded (or waiting to be)
/// from this folder, with the figures of the stages whose results changed. Records still waiting
/// in the manifest are written first, oldest first. A record the history cannot take is kept in
/// the manifest ("unrecorded") with the reason, and said on `err` as a warning: the stages' exit
/// codes never depend on it.
class HistoryRecorder {
 public:
  HistoryRecorder(const Session& session, const std::filesystem::path& dir, const HistoryLocation& at);
  /// True when this run's record landed in the history now.
  bool record(const std::vector<StageOutcome>& outcomes, Manifest& manifest, const std::filesystem::path& manifest_path,
              std::ostream& out, std::ostream& err) const;

 private:
  HistorySession session_record(const std::vector<StageOutcome>& outcomes, const Manifest& manifest,
                                const std::vector<Stage>& changed) const;
  const Session& session_;
  std::filesystem::path dir_;
  HistoryLocation at_;
};

/// A record as the manifest keeps it, and back (InputError naming `where` when it is not one).
nlohmann::json record_json(const HistorySession& s);
HistorySession record_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace inswb::session::detail
