// The SQLite history store (history_store.hpp). The schema is history_schema.cpp's, version 3:
//   schema_version(version, applied_at, inswb_version)              one row per migration applied
//   meta(key, value)                                                 schema_version '1': older inswb's check
//   sessions(id, serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, exit_code,
//            record_key)                                             record_key unique: a push lands once
//   stages(session_id, stage, exit_code, verdict, files)            files: JSON {file: sha256}
//   figures(session_id, stage, name, unit, value, sigma, bound)      SI; bound 1: an upper bound only
//   stage_confidence(session_id, stage, confidence)                  the allan stage's level
// A file of an inswb before schema 3 (meta.revision 1 or 2, no schema_version table) is migrated in
// the same one transaction.
#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/history_store.hpp>
#include <thread>
#include <unordered_map>

#include "history_schema.hpp"

namespace inswb::session {
namespace {

constexpr int kBusyTimeoutMs = 30000;  // concurrent writers wait for each other this long

// The sessions of one unit: its serial as text, or as the same bytes stored as a BLOB by another
// tool (IN keeps the serial index for both).
const char* kOfUnit = "serial IN (?1, CAST(?1 AS BLOB))";

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& file) : file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK)
      throw InputError(file_, 0, 0, std::string("history: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& text(int i, const std::string& v) {
    sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& integer(int i, long long v) {
    sqlite3_bind_int64(st_, i, v);
    return *this;
  }
  Statement& real(int i, double v) {
    sqlite3_bind_double(st_, i, v);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError(file_, 0, 0, std::string("history: ") + sqlite3_errmsg(sqlite3_db_handle(st_)));
  }
  // All of its bytes: a serial with a NUL in it, or a BLOB, is not cut short.
  std::string column_text(int i) const {
    const unsigned char* t = sqlite3_column_text(st_, i);
    if (!t) return "";
    return std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(st_, i)));
  }
  long long column_int(int i) const { return sqlite3_column_int64(st_, i); }
  double column_real(int i) const { return sqlite3_column_double(st_, i); }

 private:
  sqlite3_stmt* st_ = nullptr;
  std::string file_;
};

class SqliteHistory final : public HistoryStore {
 public:
  SqliteHistory(const std::filesystem::path& file, HistoryAccess access) : file_(file.string()) {
    try {
      open_checked(file, access);
    } catch (...) {  // no destructor runs for a constructor that throws: the connection is closed here
      sqlite3_close(db_);
      throw;
    }
  }
  ~SqliteHistory() override { sqlite3_close(db_); }
  SqliteHistory(const SqliteHistory&) = delete;
  SqliteHistory& operator=(const SqliteHistory&) = delete;

 private:
  void open_checked(const std::filesystem::path& file, HistoryAccess access) {
    if (access == HistoryAccess::kRead) {
      open(file_, SQLITE_OPEN_READONLY);
      // A WAL file read where nobody may write (a read-only share, another user's file) has no
      // shared-memory file to make: read it as the immutable file it is then.
      if (!schema_version_readable()) {
        sqlite3_close(db_);
        db_ = nullptr;
        open("file:" + uri_path(file) + "?immutable=1", SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
      }
    } else {
      open(file_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
      use_wal();
      migrate();
      return;
    }
    std::string by;
    version_ = stored_version(&by);
    if (version_ > kHistorySchemaVersion)
      throw HistoryUnavailable(file_, 0, 0, detail::newer_schema_reason(version_, by));
    if (version_ < 1) throw InputError(file_, 0, 0, "history: not an inswb history (no sessions table)");
  }

 public:
  int schema_version() const override { return version_; }

  Recorded record(const HistorySession& s) override {
    exec("BEGIN IMMEDIATE");  // takes the write lock now: a concurrent writer waits (busy timeout), never deadlocks
    try {
      if (const auto id = recorded_as(s.record_key)) {
        exec("COMMIT");
        return {*id, false};
      }
      Statement ins(db_,
                    "INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, "
                    "inswb_version, exit_code, record_key)"
                    " VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    file_);
      if (!s.record_key.empty()) ins.text(10, s.record_key);  // unbound: NULL
      ins.text(1, s.serial)
          .text(2, s.name)
          .text(3, s.date)
          .text(4, s.operator_name)
          .text(5, s.recorded_at)
          .text(6, s.session_file)
          .text(7, s.out_dir)
          .text(8, s.inswb_version)
          .integer(9, s.exit_code)
          .step();
      const long long id = sqlite3_last_insert_rowid(db_);
      for (const HistoryStage& st : s.stages) {
        Statement q(db_, "INSERT INTO stages VALUES(?, ?, ?, ?, ?)", file_);
        q.integer(1, id).text(2, st.stage).integer(3, st.exit_code).text(4, st.verdict).text(5, st.files.dump()).step();
      }
      for (const HistoryStage& st : s.stages) {
        if (!st.confidence) continue;
        Statement q(db_, "INSERT INTO stage_confidence(session_id, stage, confidence) VALUES(?, ?, ?)", file_);
        q.integer(1, id).text(2, st.stage).real(3, *st.confidence).step();
      }
      for (const HistoryFigure& f : s.figures) {
        Statement q(db_, "INSERT INTO figures VALUES(?, ?, ?, ?, ?, ?, ?)", file_);
        q.integer(1, id)
            .text(2, f.stage)
            .text(3, f.name)
            .text(4, f.unit)
            .real(5, f.value)
            .real(6, f.sigma)
            .integer(7, f.bound_only)
            .step();
      }
      exec("COMMIT");
      return {id, true};
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  std::vector<HistorySession> sessions(const std::string& serial) const override {
    return load(std::string("WHERE ") + kOfUnit, &serial);
  }

  std::vector<HistorySession> all_sessions() const override { return load("", nullptr); }

  std::vector<std::pair<std::string, std::string>> units() const override {
    std::vector<std::pair<std::string, std::string>> out;
    Statement q(db_, "SELECT serial, MAX(name) FROM sessions GROUP BY serial ORDER BY serial", file_);
    while (q.step()) out.emplace_back(q.column_text(0), q.column_text(1));
    return out;
  }

 private:
  void open(const std::string& name, int flags) {
    if (sqlite3_open_v2(name.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "cannot open";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(file_, 0, 0, "history: " + why);
    }
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  }

  // False when the file opened but cannot be read as it is (no -shm can be made beside a WAL file);
  // a file that is no history at all is said by the schema check.
  bool schema_version_readable() {
    sqlite3_stmt* st = nullptr;
    int rc = sqlite3_prepare_v2(db_, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &st, nullptr);
    if (rc == SQLITE_OK) rc = sqlite3_step(st);
    sqlite3_finalize(st);
    return rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE || rc == SQLITE_ERROR || rc == SQLITE_NOTADB;
  }

  static std::string uri_path(const std::filesystem::path& file) {
    std::string out;
    for (const char c : std::filesystem::absolute(file).string()) {
      if (c == '%' || c == '?' || c == '#') {
        char b[4];
        std::snprintf(b, sizeof b, "%%%02X", static_cast<unsigned char>(c));
        out += b;
      } else {
        out += c;
      }
    }
    return out;
  }

  // The sessions that `where` selects (oldest first within a unit), with their stages and figures
  // in one pass over each table: the cost grows with the rows, not with their square.
  std::vector<HistorySession> load(const std::string& where, const std::string* serial) const {
    std::vector<HistorySession> out;
    std::unordered_map<long long, std::size_t> index;
    {
      Statement q(db_,
                  ("SELECT id, serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, "
                   "exit_code FROM sessions " +
                   where + " ORDER BY " + (serial ? "" : "serial, ") + "date, recorded_at, id")
                      .c_str(),
                  file_);
      if (serial) q.text(1, *serial);
      while (q.step()) {
        HistorySession s;
        s.id = q.column_int(0);
        s.serial = q.column_text(1);
        s.name = q.column_text(2);
        s.date = q.column_text(3);
        s.operator_name = q.column_text(4);
        s.recorded_at = q.column_text(5);
        s.session_file = q.column_text(6);
        s.out_dir = q.column_text(7);
        s.inswb_version = q.column_text(8);
        s.exit_code = static_cast<int>(q.column_int(9));
        index.emplace(s.id, out.size());
        out.push_back(std::move(s));
      }
    }
    if (out.empty()) return out;
    const std::string of =
        serial ? std::string(" WHERE session_id IN (SELECT id FROM sessions WHERE ") + kOfUnit + ")" : "";
    {
      Statement st(db_,
                   ("SELECT session_id, stage, exit_code, verdict, files FROM stages" + of + " ORDER BY rowid").c_str(),
                   file_);
      if (serial) st.text(1, *serial);
      while (st.step()) {
        const auto it = index.find(st.column_int(0));
        if (it == index.end()) continue;
        nlohmann::json files = nlohmann::json::parse(st.column_text(4), nullptr, false);
        if (files.is_discarded()) files = nullptr;
        out[it->second].stages.push_back(
            {st.column_text(1), static_cast<int>(st.column_int(2)), st.column_text(3), std::move(files)});
      }
    }
    load_confidence(of, serial, index, out);
    Statement f(
        db_,
        ("SELECT session_id, stage, name, unit, value, sigma, bound FROM figures" + of + " ORDER BY rowid").c_str(),
        file_);
    if (serial) f.text(1, *serial);
    while (f.step()) {
      const auto it = index.find(f.column_int(0));
      if (it == index.end()) continue;
      out[it->second].figures.push_back({f.column_text(1), f.column_text(2), f.column_text(3), f.column_real(4),
                                         f.column_real(5), f.column_int(6) != 0});
    }
    return out;
  }

  // WAL mode, outside a transaction. Switching a new file to it takes an exclusive lock for which
  // SQLite does not call the busy handler: writers creating one file at once retry here, within
  // the same busy timeout.
  void use_wal() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
    for (;;) {
      const int rc = sqlite3_exec(db_, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr);
      if (rc == SQLITE_OK) return;
      if ((rc & 0xff) != SQLITE_BUSY && (rc & 0xff) != SQLITE_LOCKED) break;
      if (std::chrono::steady_clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    exec("PRAGMA journal_mode=WAL");  // says why, naming the file
  }

  // The schema created, or an older file migrated to it, in one transaction (a concurrent opener
  // waits for it, then finds nothing to do): the file is at kHistorySchemaVersion or untouched.
  void migrate() {
    exec("BEGIN IMMEDIATE");
    try {
      std::string by;
      version_ = stored_version(&by);
      if (version_ > kHistorySchemaVersion)
        throw HistoryUnavailable(file_, 0, 0, detail::newer_schema_reason(version_, by));
      if (version_ < 0) throw InputError(file_, 0, 0, "history: not an inswb history (it holds other tables)");
      if (!table_exists("schema_version")) {
        exec(
            "CREATE TABLE schema_version(version INTEGER PRIMARY KEY, applied_at TEXT NOT NULL,"
            " inswb_version TEXT NOT NULL)");
        for (int v = 1; v <= version_; ++v) note_version(v, "", "before schema 3");
      }
      for (const detail::Migration& m : detail::history_migrations()) {
        if (m.version <= version_) continue;
        exec(m.sqlite);
        note_version(m.version, app::now_iso(), app::version());
      }
      version_ = kHistorySchemaVersion;
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  // The file's version: its schema_version table's, else (inswb before schema 3) 1 or 2 as its
  // tables say; 0 for an empty file, -1 for a SQLite file of other tables.
  int stored_version(std::string* migrated_by) const {
    if (table_exists("schema_version")) {
      Statement q(db_, "SELECT version, inswb_version FROM schema_version ORDER BY version DESC LIMIT 1", file_);
      if (!q.step()) return 0;
      *migrated_by = q.column_text(1);
      return static_cast<int>(q.column_int(0));
    }
    if (!table_exists("meta")) {
      Statement any(db_, "SELECT count(*) FROM sqlite_master", file_);
      any.step();
      return any.column_int(0) == 0 ? 0 : -1;
    }
    Statement v(db_, "SELECT value FROM meta WHERE key = 'schema_version'", file_);
    if (!v.step() || v.column_text(0) != "1")
      throw InputError(file_, 0, 0, "history: not an inswb history of schema 1");
    return table_exists("stage_confidence") ? 2 : 1;
  }

  bool table_exists(const char* name) const {
    Statement t(db_, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?", file_);
    t.text(1, name);
    return t.step();
  }

  void note_version(int v, const std::string& at, const std::string& by) {
    Statement q(db_, "INSERT INTO schema_version VALUES(?, ?, ?)", file_);
    q.integer(1, v).text(2, at).text(3, by).step();
  }

  // The id of the session recorded under `key` (none for an empty key).
  std::optional<long long> recorded_as(const std::string& key) const {
    if (key.empty()) return std::nullopt;
    Statement q(db_, "SELECT id FROM sessions WHERE record_key = ?", file_);
    q.text(1, key);
    if (!q.step()) return std::nullopt;
    return q.column_int(0);
  }

  // The levels of the selected sessions' stages; a file of schema 1 (opened to read) has none.
  void load_confidence(const std::string& of, const std::string* serial,
                       const std::unordered_map<long long, std::size_t>& index,
                       std::vector<HistorySession>& out) const {
    if (version_ < 2) return;
    Statement c(db_, ("SELECT session_id, stage, confidence FROM stage_confidence" + of + " ORDER BY rowid").c_str(),
                file_);
    if (serial) c.text(1, *serial);
    while (c.step()) {
      const auto it = index.find(c.column_int(0));
      if (it == index.end()) continue;
      for (HistoryStage& st : out[it->second].stages)
        if (st.stage == c.column_text(1)) st.confidence = c.column_real(2);
    }
  }

  void exec(const char* sql) {
    char* msg = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
      const std::string why = msg ? msg : "error";
      sqlite3_free(msg);
      throw InputError(file_, 0, 0, "history: " + why);
    }
  }
  sqlite3* db_ = nullptr;
  std::string file_;
  int version_ = 0;
};

}  // namespace

std::unique_ptr<HistoryStore> open_sqlite_history(const std::filesystem::path& file, HistoryAccess access) {
  std::error_code ec;
  if (access == HistoryAccess::kWrite && !file.parent_path().empty())
    std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) throw HistoryUnavailable(file.string(), 0, 0, "history: cannot make its folder: " + ec.message());
  return std::make_unique<SqliteHistory>(file, access);
}

}  // namespace inswb::session
