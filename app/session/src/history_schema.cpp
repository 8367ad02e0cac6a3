// The history's migrations (history_schema.hpp). A migration only adds (a table, a column, an
// index), so that an inswb of an older schema that only checks meta.schema_version = '1' still
// writes into a newer SQLite file; PostgreSQL histories start at the current version.
#include "history_schema.hpp"

#include <inswb/app/json_io.hpp>
#include <inswb/session/history_store.hpp>

namespace inswb::session::detail {

const std::vector<Migration>& history_migrations() {
  static const std::vector<Migration> migrations = {
      {1, "sessions, their stages and key figures",
       // meta.schema_version '1' is what inswb before schema 3 checks on opening a file.
       "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT);"
       "INSERT OR IGNORE INTO meta VALUES('schema_version', '1');"
       "CREATE TABLE sessions(id INTEGER PRIMARY KEY AUTOINCREMENT, serial TEXT NOT NULL, name TEXT, date TEXT,"
       " operator TEXT, recorded_at TEXT, session_file TEXT, out_dir TEXT, inswb_version TEXT, exit_code INTEGER);"
       "CREATE INDEX sessions_serial ON sessions(serial);"
       "CREATE TABLE stages(session_id INTEGER REFERENCES sessions(id), stage TEXT, exit_code INTEGER, verdict TEXT,"
       " files TEXT);"
       "CREATE TABLE figures(session_id INTEGER REFERENCES sessions(id), stage TEXT, name TEXT, unit TEXT, value REAL,"
       " sigma REAL, bound INTEGER);"
       "CREATE INDEX stages_session ON stages(session_id);"
       "CREATE INDEX figures_session ON figures(session_id);",
       // row_id keeps the insertion order that SQLite's rowid keeps.
       "CREATE TABLE sessions(id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY, serial text NOT NULL, name text,"
       " date text, operator text, recorded_at text, session_file text, out_dir text, inswb_version text,"
       " exit_code integer);"
       "CREATE INDEX sessions_serial ON sessions(serial);"
       "CREATE TABLE stages(row_id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY,"
       " session_id bigint NOT NULL REFERENCES sessions(id), stage text, exit_code integer, verdict text, files text);"
       "CREATE TABLE figures(row_id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY,"
       " session_id bigint NOT NULL REFERENCES sessions(id), stage text, name text, unit text,"
       " value double precision, sigma double precision, bound integer);"
       "CREATE INDEX stages_session ON stages(session_id);"
       "CREATE INDEX figures_session ON figures(session_id);"},
      {2, "the allan stage's confidence level",
       "CREATE TABLE stage_confidence(session_id INTEGER REFERENCES sessions(id), stage TEXT, confidence REAL);"
       "CREATE INDEX stage_confidence_session ON stage_confidence(session_id);"
       "INSERT OR REPLACE INTO meta VALUES('revision', '2');",  // what inswb before schema 3 reads
       "CREATE TABLE stage_confidence(row_id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY,"
       " session_id bigint NOT NULL REFERENCES sessions(id), stage text, confidence double precision);"
       "CREATE INDEX stage_confidence_session ON stage_confidence(session_id);"},
      // A key per record: a session pushed twice, or retried after a commit whose answer was lost,
      // lands once. NULL (an older inswb's record) is never equal to another.
      {3, "a unique key per record (idempotent push)",
       "ALTER TABLE sessions ADD COLUMN record_key TEXT;"
       "CREATE UNIQUE INDEX sessions_record_key ON sessions(record_key);",
       "ALTER TABLE sessions ADD COLUMN record_key text;"
       "CREATE UNIQUE INDEX sessions_record_key ON sessions(record_key);"},
  };
  static_assert(kHistorySchemaVersion == 3, "a new schema version needs its migration here");
  return migrations;
}

std::string newer_schema_reason(int store_version, const std::string& migrated_by) {
  return "history: schema version " + std::to_string(store_version) +
         (migrated_by.empty() ? "" : " (migrated by inswb " + migrated_by + ")") + " is newer than this inswb " +
         app::version() + " knows (schema version " + std::to_string(kHistorySchemaVersion) + "): use a newer inswb";
}

}  // namespace inswb::session::detail
