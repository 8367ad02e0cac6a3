// The PostgreSQL history store (history_store.hpp) through libpq: the tables of history_schema.cpp,
// one transaction per record as in the SQLite store (READ COMMITTED: concurrent writers of one
// unit or many each insert their own rows; the unique record_key makes a retried record land
// once). Every failure is HistoryUnavailable naming the location as shown (never a password)
// and libpq's or the server's reason.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <inswb/app/json_io.hpp>
#include <inswb/session/history_store.hpp>
#include <optional>
#include <unordered_map>

#include "history_schema.hpp"
#include "pg_connection.hpp"

namespace inswb::session {
namespace {

using detail::Params;
using detail::PgConnection;
using detail::PgResult;

// A constant of inswb's own for pg_advisory_xact_lock: one migration at a time per database.
constexpr long long kMigrationLock = 0x696e7377623239;  // "inswb29"

std::string number(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "Infinity" : "-Infinity";
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);  // shortest text that reads back to the same double
  return std::string(b, r.ptr);
}

// "INSERT INTO table(columns) VALUES ($1, ..), (..)" for `rows` rows of `width` parameters.
std::string insert_rows(const char* table_and_columns, std::size_t rows, std::size_t width) {
  std::string sql = std::string("INSERT INTO ") + table_and_columns + " VALUES ";
  std::size_t n = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    sql += r ? ", (" : "(";
    for (std::size_t c = 0; c < width; ++c) sql += (c ? ", $" : "$") + std::to_string(++n);
    sql += ")";
  }
  return sql;
}

class PostgresHistory final : public HistoryStore {
 public:
  PostgresHistory(const std::string& conninfo, const std::string& shown, HistoryAccess access) : db_(conninfo, shown) {
    std::string by;
    version_ = stored_version(&by);
    if (version_ > kHistorySchemaVersion)
      throw HistoryUnavailable(shown, 0, 0, detail::newer_schema_reason(version_, by));
    if (access == HistoryAccess::kWrite && version_ < kHistorySchemaVersion) migrate();
  }

  int schema_version() const override { return version_; }

  Recorded record(const HistorySession& s) override {
    db_.exec("BEGIN");
    try {
      const std::optional<std::string> key = s.record_key.empty() ? std::nullopt : std::optional(s.record_key);
      const PgResult ins = db_.exec(
          "INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, "
          "exit_code, record_key) VALUES($1, $2, $3, $4, $5, $6, $7, $8, $9, $10) "
          "ON CONFLICT (record_key) DO NOTHING RETURNING id",
          {s.serial, s.name, s.date, s.operator_name, s.recorded_at, s.session_file, s.out_dir, s.inswb_version,
           std::to_string(s.exit_code), key});
      if (ins.rows() == 0) {  // recorded before under this key (a push repeated, a retry after a lost answer)
        const PgResult was = db_.exec("SELECT id FROM sessions WHERE record_key = $1", {key});
        db_.exec("COMMIT");
        return {was.integer(0, 0), false};
      }
      const long long id = ins.integer(0, 0);
      insert_children(id, s);
      db_.exec("COMMIT");
      return {id, true};
    } catch (...) {
      db_.rollback();
      throw;
    }
  }

  std::vector<HistorySession> sessions(const std::string& serial) const override { return load(&serial); }
  std::vector<HistorySession> all_sessions() const override { return load(nullptr); }

  std::vector<std::pair<std::string, std::string>> units() const override {
    std::vector<std::pair<std::string, std::string>> out;
    if (version_ == 0) return out;  // no history here yet: no tables to read
    const PgResult r = db_.exec("SELECT serial, MAX(name) FROM sessions GROUP BY serial ORDER BY serial COLLATE \"C\"");
    for (int i = 0; i < r.rows(); ++i) out.emplace_back(r.text(i, 0), r.text(i, 1));
    return out;
  }

 private:
  // One multi-row INSERT per table: a session's hundred figures cost one round trip, not a hundred.
  void insert_children(long long id, const HistorySession& s) {
    const std::string sid = std::to_string(id);
    if (!s.stages.empty()) {
      Params p;
      for (const HistoryStage& st : s.stages)
        p.insert(p.end(), {sid, st.stage, std::to_string(st.exit_code), st.verdict, st.files.dump()});
      db_.exec(insert_rows("stages(session_id, stage, exit_code, verdict, files)", s.stages.size(), 5), p);
    }
    Params c;
    std::size_t levels = 0;
    for (const HistoryStage& st : s.stages)
      if (st.confidence) {
        c.insert(c.end(), {sid, st.stage, number(*st.confidence)});
        ++levels;
      }
    if (levels) db_.exec(insert_rows("stage_confidence(session_id, stage, confidence)", levels, 3), c);
    constexpr std::size_t kRowsPerStatement = 4000;  // 7 parameters each: under libpq's 65535
    for (std::size_t from = 0; from < s.figures.size(); from += kRowsPerStatement) {
      const std::size_t n = std::min(kRowsPerStatement, s.figures.size() - from);
      Params f;
      for (std::size_t i = from; i < from + n; ++i) {
        const HistoryFigure& x = s.figures[i];
        f.insert(f.end(), {sid, x.stage, x.name, x.unit, number(x.value), number(x.sigma), x.bound_only ? "1" : "0"});
      }
      db_.exec(insert_rows("figures(session_id, stage, name, unit, value, sigma, bound)", n, 7), f);
    }
  }

  // 0 when the database holds no inswb history yet.
  int stored_version(std::string* migrated_by) const {
    if (db_.exec("SELECT to_regclass('schema_version') IS NULL").text(0, 0) == "t") return 0;
    const PgResult r = db_.exec("SELECT version, inswb_version FROM schema_version ORDER BY version DESC LIMIT 1");
    if (r.rows() == 0) return 0;
    *migrated_by = r.text(0, 1);
    return static_cast<int>(r.integer(0, 0));
  }

  // The missing migrations in one transaction, one migrating process at a time: a session-level
  // advisory lock taken before the transaction begins, so that a second first-writer, let in when
  // the first commits, starts its transaction after that commit and sees its tables (a lock taken
  // inside the transaction would leave it with the catalog it looked at before waiting). DDL needs
  // the tables' owner: a role that may only insert and select is told who must migrate.
  void migrate() {
    const std::string lock = std::to_string(kMigrationLock);
    db_.exec("SELECT pg_advisory_lock(" + lock + ")");
    try {
      db_.exec("BEGIN");
      std::string by;
      version_ = stored_version(&by);
      if (version_ > kHistorySchemaVersion)
        throw HistoryUnavailable(db_.shown(), 0, 0, detail::newer_schema_reason(version_, by));
      if (version_ == 0)
        apply(
            "CREATE TABLE schema_version(version integer PRIMARY KEY, applied_at text NOT NULL,"
            " inswb_version text NOT NULL)");
      for (const detail::Migration& m : detail::history_migrations()) {
        if (m.version <= version_) continue;
        apply(m.postgres);
        db_.exec("INSERT INTO schema_version VALUES($1, $2, $3)",
                 {std::to_string(m.version), app::now_iso(), std::string(app::version())});
      }
      db_.exec("COMMIT");
      version_ = kHistorySchemaVersion;
    } catch (...) {
      db_.rollback();
      db_.unlock(lock);
      throw;
    }
    db_.unlock(lock);
  }

  // A migration's statements; a role without DDL (SQLSTATE 42501) is told who must migrate.
  void apply(const char* sql) {
    std::string sqlstate;
    try {
      db_.run(sql, &sqlstate);
    } catch (const HistoryUnavailable& e) {
      if (sqlstate != "42501") throw;
      throw HistoryUnavailable(db_.shown(), 0, 0,
                               e.reason() + " (migrating the history to schema version " +
                                   std::to_string(kHistorySchemaVersion) + " as role " + db_.user() +
                                   ": the tables' owner runs `inswb history migrate --db …` once, docs/history.md)");
    }
  }

  // The sessions of one unit (or all), oldest first, with their stages and figures, read in one
  // snapshot (a writer committing meanwhile is wholly in or wholly out).
  std::vector<HistorySession> load(const std::string* serial) const {
    if (version_ == 0) return {};  // no history here yet: no tables to read
    db_.exec("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY");
    try {
      std::vector<HistorySession> out = load_in_snapshot(serial);
      db_.exec("COMMIT");
      return out;
    } catch (...) {
      db_.rollback();
      throw;
    }
  }

  std::vector<HistorySession> load_in_snapshot(const std::string* serial) const {
    const Params p = serial ? Params{*serial} : Params{};
    const std::string where = serial ? " WHERE serial = $1" : "";
    const PgResult r = db_.exec(
        "SELECT id, serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, exit_code "
        "FROM sessions" +
            where + " ORDER BY " + (serial ? "" : "serial COLLATE \"C\", ") + "date, recorded_at, id",
        p);
    std::vector<HistorySession> out;
    std::unordered_map<long long, std::size_t> index;
    for (int i = 0; i < r.rows(); ++i) {
      HistorySession s;
      s.id = r.integer(i, 0);
      s.serial = r.text(i, 1);
      s.name = r.text(i, 2);
      s.date = r.text(i, 3);
      s.operator_name = r.text(i, 4);
      s.recorded_at = r.text(i, 5);
      s.session_file = r.text(i, 6);
      s.out_dir = r.text(i, 7);
      s.inswb_version = r.text(i, 8);
      s.exit_code = r.null(i, 9) ? 0 : static_cast<int>(r.integer(i, 9));
      index.emplace(s.id, out.size());
      out.push_back(std::move(s));
    }
    if (out.empty()) return out;
    const std::string of = serial ? " WHERE session_id IN (SELECT id FROM sessions WHERE serial = $1)" : "";
    const PgResult st =
        db_.exec("SELECT session_id, stage, exit_code, verdict, files FROM stages" + of + " ORDER BY row_id", p);
    for (int i = 0; i < st.rows(); ++i) {
      const auto it = index.find(st.integer(i, 0));
      if (it == index.end()) continue;
      nlohmann::json files = nlohmann::json::parse(st.text(i, 4), nullptr, false);
      if (files.is_discarded()) files = nullptr;
      out[it->second].stages.push_back(
          {st.text(i, 1), st.null(i, 2) ? 0 : static_cast<int>(st.integer(i, 2)), st.text(i, 3), std::move(files)});
    }
    if (version_ >= 2) {
      const PgResult c =
          db_.exec("SELECT session_id, stage, confidence FROM stage_confidence" + of + " ORDER BY row_id", p);
      for (int i = 0; i < c.rows(); ++i) {
        const auto it = index.find(c.integer(i, 0));
        if (it == index.end()) continue;
        for (HistoryStage& x : out[it->second].stages)
          if (x.stage == c.text(i, 1)) x.confidence = c.real(i, 2);
      }
    }
    const PgResult f =
        db_.exec("SELECT session_id, stage, name, unit, value, sigma, bound FROM figures" + of + " ORDER BY row_id", p);
    for (int i = 0; i < f.rows(); ++i) {
      const auto it = index.find(f.integer(i, 0));
      if (it == index.end()) continue;
      out[it->second].figures.push_back({f.text(i, 1), f.text(i, 2), f.text(i, 3), f.real(i, 4), f.real(i, 5),
                                         !f.null(i, 6) && f.integer(i, 6) != 0});
    }
    return out;
  }

  PgConnection db_;
  int version_ = 0;
};

}  // namespace

std::unique_ptr<HistoryStore> open_postgres_history(const std::string& conninfo, const std::string& shown,
                                                    HistoryAccess access) {
  return std::make_unique<PostgresHistory>(conninfo, shown, access);
}

}  // namespace inswb::session
