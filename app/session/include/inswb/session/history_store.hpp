#pragma once
// The units' history (docs/sessions.md "History"): one row per session and stage with
// the key figures and the result files' hashes. One small interface, so that a server database
// can follow the embedded SQLite one.
#include <filesystem>
#include <inswb/app/history_json.hpp>
#include <memory>
#include <string>
#include <vector>

namespace inswb::session {

using app::HistoryFigure;
using app::HistorySession;
using app::HistoryStage;

class HistoryStore {
 public:
  virtual ~HistoryStore() = default;
  /// One transaction: the session, its stages and figures all land or none; returns its id.
  virtual long long record(const HistorySession& session) = 0;
  /// The unit's sessions, oldest first, with their stages and figures.
  virtual std::vector<HistorySession> sessions(const std::string& serial) const = 0;
  /// Every session of every unit, by serial, each unit's oldest first.
  virtual std::vector<HistorySession> all_sessions() const = 0;
  /// Every serial in the store with its unit name.
  virtual std::vector<std::pair<std::string, std::string>> units() const = 0;
};

/// The embedded store: SQLite in WAL mode with a busy timeout, so that concurrent `inswb run`
/// of different units on one file all land. InputError naming the file when it cannot be opened
/// or is not an inswb history.
enum class HistoryAccess { kRead, kWrite };
/// kRead opens the file read-only and changes nothing in it (a read-only file or share is read);
/// kWrite creates it and its schema when missing.
std::unique_ptr<HistoryStore> open_sqlite_history(const std::filesystem::path& file,
                                                  HistoryAccess access = HistoryAccess::kWrite);

/// $INSWB_HISTORY_DB, else $XDG_DATA_HOME/inswb/history.sqlite, else ~/.local/share/inswb/history.sqlite.
std::filesystem::path default_history_path();

/// The SQLite file that `--db given` (empty: default_history_path()) names. InputError (exit 2)
/// for a URL or a libpq keyword string, which is never taken for a file path: the message names
/// its scheme only, never the rest (a password may be in it).
std::filesystem::path history_file(const std::string& given);

/// The key figures of the result files in `dir` (calibrations, thermal_calibration.json,
/// noise.json, alignment.json).
std::vector<HistoryFigure> figures_of(const std::filesystem::path& dir);

/// The triads ("accelerometer", "gyro") a thermal_calibration.json models; InputError naming the
/// file when it is not one.
std::vector<std::string> thermal_models_of(const std::filesystem::path& file);

}  // namespace inswb::session
