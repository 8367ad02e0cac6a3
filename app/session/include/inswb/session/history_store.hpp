#pragma once
// The units' history (docs/sessions.md "History"): one row per session and stage with
// the key figures and the result files' hashes. One small interface, so that a server database
// can follow the embedded SQLite one.
#include <filesystem>
#include <inswb/app/history_json.hpp>
#include <inswb/devices/error.hpp>
#include <memory>
#include <string>
#include <vector>

namespace inswb::session {

using app::HistoryFigure;
using app::HistorySession;
using app::HistoryStage;

/// What record() did: the session's id, and whether it was added (false: a record of the same
/// key was already there, e.g. pushed before, and nothing was written).
struct Recorded {
  long long id = 0;
  bool added = false;
};

class HistoryStore {
 public:
  virtual ~HistoryStore() = default;
  /// One transaction: the session, its stages and figures all land or none. A session whose
  /// record_key is already in the store is not written again (idempotent push).
  virtual Recorded record(const HistorySession& session) = 0;
  /// The unit's sessions, oldest first, with their stages and figures.
  virtual std::vector<HistorySession> sessions(const std::string& serial) const = 0;
  /// Every session of every unit, by serial, each unit's oldest first.
  virtual std::vector<HistorySession> all_sessions() const = 0;
  /// Every serial in the store with its unit name.
  virtual std::vector<std::pair<std::string, std::string>> units() const = 0;
  /// The schema version the store is at (kHistorySchemaVersion once opened to write); 0 for a
  /// server database opened to read that holds no history yet (it reads as empty).
  virtual int schema_version() const = 0;
};

/// The schema this inswb writes (docs/history.md "Schema"); a store at a higher version is refused
/// with both versions named, a lower one is migrated in one transaction when opened to write.
constexpr int kHistorySchemaVersion = 3;

/// A history that cannot be reached or written now (server down, connection lost, permission
/// denied, a newer schema): `inswb run` keeps the record in its folder for `inswb history push`.
class HistoryUnavailable : public InputError {
 public:
  using InputError::InputError;
};

enum class HistoryAccess { kRead, kWrite };

/// Where a history lives: a SQLite file, or a PostgreSQL database reached through libpq.
struct HistoryLocation {
  enum class Kind { kSqlite, kPostgres };
  Kind kind = Kind::kSqlite;
  std::filesystem::path file;  // kSqlite
  std::string conninfo;        // kPostgres: as given; may hold a password, so never shown
  /// What messages, the manifest and result files name: the file, or
  /// postgresql://user@host:port/dbname (never a password or other secret).
  std::string shown;
  /// What the run folder's manifest keys its records by: the database, whichever role reaches
  /// it (a SQLite file's absolute path; postgresql://host:port/dbname).
  std::string key;
};

/// The history that `--db given` (empty: $INSWB_HISTORY_DB, else the default file) names: a
/// postgresql:// or postgres:// URL or a libpq keyword string (host=… dbname=…) is a server; any
/// other URL is refused by its scheme (InputError, exit 2); anything else is a SQLite file.
HistoryLocation history_location(const std::string& given);

/// The store at `location`. kRead changes nothing (a SQLite file is opened read-only, a server's
/// schema is not migrated); kWrite creates or migrates the schema. HistoryUnavailable when it
/// cannot be reached or opened that way now, naming location.shown and the reason (libpq's own).
std::unique_ptr<HistoryStore> open_history(const HistoryLocation& location, HistoryAccess access);

/// False when nothing can be read there yet: a SQLite file that does not exist. A server is
/// assumed to hold one (opening it says otherwise).
bool history_may_exist(const HistoryLocation& location);

/// The embedded store: SQLite in WAL mode with a busy timeout, so that concurrent `inswb run`
/// of different units on one file all land. InputError naming the file when it cannot be opened
/// or is not an inswb history.
/// kRead opens the file read-only and changes nothing in it (a read-only file or share is read);
/// kWrite creates it and its schema when missing.
std::unique_ptr<HistoryStore> open_sqlite_history(const std::filesystem::path& file,
                                                  HistoryAccess access = HistoryAccess::kWrite);

/// The server store through libpq (conninfo: a URL or keyword string; shown: what messages name).
std::unique_ptr<HistoryStore> open_postgres_history(const std::string& conninfo, const std::string& shown,
                                                    HistoryAccess access);

/// $INSWB_HISTORY_DB, else $XDG_DATA_HOME/inswb/history.sqlite, else ~/.local/share/inswb/history.sqlite.
std::filesystem::path default_history_path();

/// The key figures of the result files in `dir` (calibrations, thermal_calibration.json,
/// noise.json, alignment.json).
std::vector<HistoryFigure> figures_of(const std::filesystem::path& dir);

/// The triads ("accelerometer", "gyro") a thermal_calibration.json models; InputError naming the
/// file when it is not one.
std::vector<std::string> thermal_models_of(const std::filesystem::path& file);

}  // namespace inswb::session
