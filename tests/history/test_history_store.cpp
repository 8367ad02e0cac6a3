// The history stores, SQLite and PostgreSQL, held to one suite (docs/history.md): every field read
// back as written, a record key that lands once, eight concurrent writers that neither lose nor
// duplicate a record, a newer schema refused by both versions, and the migration from the
// previous schema in one transaction.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <cmath>
#include <inswb/calib/repeatability.hpp>
#include <inswb/session/history_store.hpp>
#include <limits>
#include <set>
#include <thread>

#include "pg_server.hpp"
#include "shared_data.hpp"

namespace inswb::session {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

HistorySession a_session(const std::string& serial, const std::string& key, double value) {
  HistorySession s;
  s.serial = serial;
  s.name = "unit ü 1";  // UTF-8 beyond ASCII
  s.date = "2026-12-20";
  s.operator_name = "o'brien";  // a quote: parameters, never SQL text
  s.recorded_at = "2026-12-24T10:00:00Z";
  s.session_file = "/lab/s.yaml";
  s.out_dir = "/lab/out/" + key;
  s.inswb_version = "0.9.0";
  s.exit_code = 4;
  s.record_key = key;
  s.stages = {{"accel", 0, "ok", nlohmann::json{{"accel_calibration.json", "ab12"}}},
              {"allan", 4, "spec failed", nlohmann::json{{"noise.json", "cd34"}}, 0.95},
              {"align", 0, "not selected", nlohmann::json::object()}};
  s.figures = {{"accel", "bias_x", "m/s^2", value, 1.0 / 3.0},
               {"allan", "gyro_x.white", "rad/s/sqrt(Hz)", 1e-300, 2.5e-7, true},
               {"allan", "gyro_x.bias_instability", "rad/s", -0.0, 0.0}};
  return s;
}

// A fresh store of each backend, and the SQL to look into it or change it behind the store's back.
class Stores : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = testsupport::temp_dir(std::string("history_store_") + GetParam());
    if (postgres()) {
      INSWB_REQUIRE_PG(pg_);
      db_ = testsupport::create_pg_database(pg_, "store");
      at_ = history_location(pg_.url(pg_.admin_user, db_));
    } else {
      at_ = history_location((dir_ / "h.sqlite").string());
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  bool postgres() const { return std::string(GetParam()) == "postgresql"; }

  void sql(const std::string& statements) const {
    if (postgres()) return testsupport::pg_exec(pg_, db_, statements);
    sqlite3* h = nullptr;
    sqlite3_open(at_.file.string().c_str(), &h);
    char* msg = nullptr;
    const int rc = sqlite3_exec(h, statements.c_str(), nullptr, nullptr, &msg);
    const std::string why = msg ? msg : "";
    sqlite3_free(msg);
    sqlite3_close(h);
    if (rc != SQLITE_OK) throw std::runtime_error(why);
  }

  std::string value(const std::string& query) const {
    if (postgres()) return testsupport::pg_value(pg_, db_, query);
    sqlite3* h = nullptr;
    sqlite3_open_v2(at_.file.string().c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* st = nullptr;
    std::string out = "<no row>";
    if (sqlite3_prepare_v2(h, query.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
      out = sqlite3_column_text(st, 0) ? reinterpret_cast<const char*>(sqlite3_column_text(st, 0)) : "<null>";
    sqlite3_finalize(st);
    sqlite3_close(h);
    return out;
  }

  // A table's presence, asked the backend's own way.
  bool has_table(const std::string& name) const {
    return postgres() ? value("SELECT to_regclass('" + name + "') IS NOT NULL") == "t"
                      : value("SELECT count(*) FROM sqlite_master WHERE name = '" + name + "'") == "1";
  }

  // The schema inswb wrote before schema 3 (the SQLite file of 78dc592, and the same tables on the
  // server), written by hand, holding one session of SN-OLD with a level.
  void write_previous_schema() const {
    if (postgres())
      sql("CREATE TABLE schema_version(version integer PRIMARY KEY, applied_at text NOT NULL,"
          " inswb_version text NOT NULL);"
          "INSERT INTO schema_version VALUES (1, '', 'old'), (2, '', 'old');"
          "CREATE TABLE sessions(id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY, serial text NOT NULL, name text,"
          " date text, operator text, recorded_at text, session_file text, out_dir text, inswb_version text,"
          " exit_code integer);"
          "CREATE TABLE stages(row_id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY, session_id bigint NOT NULL"
          " REFERENCES sessions(id), stage text, exit_code integer, verdict text, files text);"
          "CREATE TABLE figures(row_id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY, session_id bigint NOT NULL"
          " REFERENCES sessions(id), stage text, name text, unit text, value double precision,"
          " sigma double precision, bound integer);"
          "CREATE TABLE stage_confidence(row_id bigint GENERATED ALWAYS AS IDENTITY PRIMARY KEY, session_id bigint"
          " NOT NULL REFERENCES sessions(id), stage text, confidence double precision);");
    else
      sql("PRAGMA journal_mode=WAL;"
          "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);"
          "INSERT INTO meta VALUES('schema_version', '1'), ('revision', '2');"
          "CREATE TABLE sessions(id INTEGER PRIMARY KEY AUTOINCREMENT, serial TEXT NOT NULL, name TEXT, date TEXT,"
          " operator TEXT, recorded_at TEXT, session_file TEXT, out_dir TEXT, inswb_version TEXT, exit_code INTEGER);"
          "CREATE INDEX sessions_serial ON sessions(serial);"
          "CREATE TABLE stages(session_id INTEGER REFERENCES sessions(id), stage TEXT, exit_code INTEGER,"
          " verdict TEXT, files TEXT);"
          "CREATE TABLE figures(session_id INTEGER REFERENCES sessions(id), stage TEXT, name TEXT, unit TEXT,"
          " value REAL, sigma REAL, bound INTEGER);"
          "CREATE TABLE stage_confidence(session_id INTEGER REFERENCES sessions(id), stage TEXT, confidence REAL);");
    sql("INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version,"
        " exit_code) VALUES('SN-OLD', 'old unit', '2026-01-01', '', '2026-01-01T00:00:00Z', 's.yaml', '/old',"
        " '0.1.0', 0);"
        "INSERT INTO stages(session_id, stage, exit_code, verdict, files) VALUES(1, 'allan', 0, 'ok', '{}');"
        "INSERT INTO stage_confidence(session_id, stage, confidence) VALUES(1, 'allan', 0.9);"
        "INSERT INTO figures(session_id, stage, name, unit, value, sigma, bound)"
        " VALUES(1, 'allan', 'gyro_x.white', 'rad/s/sqrt(Hz)', 2e-6, 1e-6, 0);");
  }

  // The previous schema as it was: on the server at version 2; a SQLite file of inswb before
  // schema 3 has no schema_version table (its meta.revision says 2).
  void expect_previous_schema() const {
    if (postgres()) {
      EXPECT_EQ(value("SELECT max(version) FROM schema_version"), "2");
      EXPECT_EQ(value("SELECT count(*) FROM schema_version"), "2");
    } else {
      EXPECT_FALSE(has_table("schema_version"));
      EXPECT_EQ(value("SELECT value FROM meta WHERE key = 'revision'"), "2");
    }
  }

  fs::path dir_;
  testsupport::PgServer pg_;
  std::string db_;
  HistoryLocation at_;
};

INSTANTIATE_TEST_SUITE_P(Backends, Stores, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return std::string(info.param); });

TEST_P(Stores, EveryFieldReadsBackAsWrittenBitForBit) {
  const HistorySession in = a_session("SN-1", "k1", 0.1 + 0.2);  // not a short decimal
  const Recorded r = open_history(at_, HistoryAccess::kWrite)->record(in);
  EXPECT_TRUE(r.added);
  const auto store = open_history(at_, HistoryAccess::kRead);
  EXPECT_EQ(store->schema_version(), kHistorySchemaVersion);
  const std::vector<HistorySession> out = store->sessions("SN-1");
  ASSERT_EQ(out.size(), 1u);
  const HistorySession& s = out[0];
  EXPECT_EQ(s.id, r.id);
  EXPECT_EQ(s.name, in.name);
  EXPECT_EQ(s.operator_name, in.operator_name);
  EXPECT_EQ(s.out_dir, in.out_dir);
  EXPECT_EQ(s.exit_code, 4);
  ASSERT_EQ(s.stages.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.stages[i].stage, in.stages[i].stage);  // in the order recorded
    EXPECT_EQ(s.stages[i].verdict, in.stages[i].verdict);
    EXPECT_EQ(s.stages[i].files, in.stages[i].files);
    EXPECT_EQ(s.stages[i].confidence, in.stages[i].confidence);
  }
  ASSERT_EQ(s.figures.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.figures[i].name, in.figures[i].name);
    EXPECT_EQ(s.figures[i].value, in.figures[i].value);  // exact: the doubles' shortest round-trip text
    EXPECT_EQ(s.figures[i].sigma, in.figures[i].sigma);
    EXPECT_EQ(s.figures[i].bound_only, in.figures[i].bound_only);
  }
  EXPECT_TRUE(store->sessions("SN-2").empty());
  const auto units = store->units();
  ASSERT_EQ(units.size(), 1u);
  EXPECT_EQ(units[0], std::make_pair(std::string("SN-1"), in.name));
}

TEST_P(Stores, ARecordKeyLandsOnceAndAnotherKeyIsAnotherSession) {
  const auto store = open_history(at_, HistoryAccess::kWrite);
  const Recorded first = store->record(a_session("SN-1", "same", 1.0));
  const Recorded again = open_history(at_, HistoryAccess::kWrite)->record(a_session("SN-1", "same", 2.0));
  EXPECT_TRUE(first.added);
  EXPECT_FALSE(again.added);
  EXPECT_EQ(again.id, first.id);
  const Recorded other = store->record(a_session("SN-1", "other", 3.0));
  EXPECT_TRUE(other.added);
  const auto s = store->sessions("SN-1");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].figures[0].value, 1.0) << "the first record stays as it was";
  EXPECT_EQ(value("SELECT count(*) FROM figures"), "6");
  // Records of an inswb before schema 3 have no key: each is its own session.
  store->record(a_session("SN-1", "", 4.0));
  store->record(a_session("SN-1", "", 4.0));
  EXPECT_EQ(store->sessions("SN-1").size(), 4u);
}

// Eight writers at once, each with its own connection, two units: every record lands exactly once
// (one retry each of an already written record adds nothing), the stages and figures stay with
// their session, and the repeatability is that of exactly the values written.
TEST_P(Stores, EightConcurrentWritersNeitherLoseNorDuplicateARecord) {
  open_history(at_, HistoryAccess::kWrite);  // the schema, once, as `inswb history migrate` makes it
  constexpr int kWriters = 8, kEach = 12;
  std::atomic<int> failures{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w)
    writers.emplace_back([&, w] {
      try {
        const auto store = open_history(at_, HistoryAccess::kWrite);
        for (int i = 0; i < kEach; ++i) {
          const double v = w * 100 + i;  // the writer and its count, recoverable from the value
          HistorySession s = a_session(i % 2 ? "SN-ODD" : "SN-EVEN", std::to_string(w) + "/" + std::to_string(i), v);
          s.out_dir = std::to_string(v);
          store->record(s);
          if (i == 3 && store->record(s).added) ++failures;  // a retry: nothing added
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
        ++failures;
      }
    });
  for (auto& t : writers) t.join();
  ASSERT_EQ(failures, 0);
  const auto store = open_history(at_, HistoryAccess::kRead);
  const auto all = store->all_sessions();
  ASSERT_EQ(all.size(), static_cast<std::size_t>(kWriters * kEach));
  std::set<long long> ids;
  std::set<double> values;
  std::vector<double> odd;
  for (const HistorySession& s : all) {
    ids.insert(s.id);
    ASSERT_EQ(s.stages.size(), 3u) << s.id;
    ASSERT_EQ(s.figures.size(), 3u) << s.id;
    EXPECT_EQ(std::to_string(s.figures[0].value), s.out_dir) << "a figure left its session";
    values.insert(s.figures[0].value);
    if (s.serial == "SN-ODD") odd.push_back(s.figures[0].value);
  }
  EXPECT_EQ(ids.size(), all.size());
  EXPECT_EQ(values.size(), all.size());
  EXPECT_EQ(store->sessions("SN-ODD").size(), odd.size());
  EXPECT_EQ(odd.size(), static_cast<std::size_t>(kWriters * kEach / 2));
  // The repeatability the history gives is the one of exactly these 48 values: by hand, the
  // sample standard deviation of w*100 + i over w in 0..7, odd i in 1..11.
  double mean = 0, ss = 0;
  for (const double v : odd) mean += v / static_cast<double>(odd.size());
  for (const double v : odd) ss += (v - mean) * (v - mean);
  const auto series = app::history_series(store->sessions("SN-ODD"));
  const auto& bx = series.at("accel.bias_x");
  const calib::Repeatability r = calib::repeatability(bx.values, bx.sigmas);
  EXPECT_EQ(r.n, odd.size());
  EXPECT_NEAR(r.std, std::sqrt(ss / static_cast<double>(odd.size() - 1)), 1e-9);
}

// Eight first writers of a store that does not exist yet, released at once: one makes the schema
// (SQLite's switch to WAL, the server's migration under its advisory lock), the others wait for
// it, and every record lands.
TEST_P(Stores, EightFirstWritersOfAnEmptyStoreAllLand) {
  constexpr int kWriters = 8;
  std::atomic<int> ready{0}, landed{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w)
    writers.emplace_back([&, w] {
      ++ready;
      while (ready < kWriters) std::this_thread::yield();
      try {
        if (open_history(at_, HistoryAccess::kWrite)->record(a_session("SN-1", "first" + std::to_string(w), w)).added)
          ++landed;
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    });
  for (auto& t : writers) t.join();
  EXPECT_EQ(landed, kWriters);
  EXPECT_EQ(open_history(at_, HistoryAccess::kRead)->sessions("SN-1").size(), static_cast<std::size_t>(kWriters));
  EXPECT_EQ(value("SELECT count(*) FROM schema_version"), "3");
}

TEST_P(Stores, ASchemaNewerThanThisInswbIsRefusedNamingBothVersions) {
  open_history(at_, HistoryAccess::kWrite)->record(a_session("SN-1", "k", 1.0));
  sql("INSERT INTO schema_version VALUES(4, '2027-01-01T00:00:00Z', '9.9.9')");
  for (const HistoryAccess access : {HistoryAccess::kRead, HistoryAccess::kWrite}) {
    try {
      open_history(at_, access);
      ADD_FAILURE() << "a newer schema was opened";
    } catch (const HistoryUnavailable& e) {
      EXPECT_THAT(e.what(), HasSubstr("schema version 4 (migrated by inswb 9.9.9)"));
      EXPECT_THAT(e.what(), HasSubstr("(schema version 3)"));
    }
  }
  EXPECT_EQ(value("SELECT count(*) FROM sessions"), "1");
}

TEST_P(Stores, ThePreviousSchemaIsReadAsItIsAndMigratedInOneTransaction) {
  write_previous_schema();
  {
    const auto old = open_history(at_, HistoryAccess::kRead);  // a reader migrates nothing
    EXPECT_EQ(old->schema_version(), 2);
    const auto s = old->sessions("SN-OLD");
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].stages[0].confidence, 0.9);
    EXPECT_EQ(s[0].figures[0].value, 2e-6);
  }
  expect_previous_schema();
  const auto store = open_history(at_, HistoryAccess::kWrite);
  EXPECT_EQ(store->schema_version(), 3);
  EXPECT_EQ(value("SELECT max(version) FROM schema_version"), "3");
  EXPECT_EQ(value("SELECT count(*) FROM schema_version"), "3");
  EXPECT_EQ(store->record(a_session("SN-OLD", "new", 5.0)).added, true);
  EXPECT_FALSE(store->record(a_session("SN-OLD", "new", 5.0)).added);
  const auto s = store->sessions("SN-OLD");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].out_dir, "/old");
}

// The migration's last step fails (another tool's table holds the name of its index): nothing of
// the migration stays, and the store reads as the previous schema it was.
TEST_P(Stores, AMigrationThatFailsHalfWayLeavesThePreviousSchemaAsItWas) {
  write_previous_schema();
  sql("CREATE TABLE sessions_record_key(x integer)");
  EXPECT_THROW(open_history(at_, HistoryAccess::kWrite), InputError);
  expect_previous_schema();
  EXPECT_THROW(sql("SELECT record_key FROM sessions"), std::runtime_error);
  EXPECT_EQ(open_history(at_, HistoryAccess::kRead)->sessions("SN-OLD").size(), 1u);
}

// A file that is not there is no history (`inswb history` says so); a server database without
// one reads as empty at version 0. Neither is made by reading.
TEST_P(Stores, AReaderOfAPlaceWithoutAHistoryCreatesNothing) {
  if (postgres()) {
    EXPECT_TRUE(history_may_exist(at_));
    const auto store = open_history(at_, HistoryAccess::kRead);
    EXPECT_EQ(store->schema_version(), 0);
    EXPECT_TRUE(store->sessions("SN-1").empty());
    EXPECT_TRUE(store->all_sessions().empty());
    EXPECT_TRUE(store->units().empty());
    EXPECT_FALSE(has_table("sessions"));
    EXPECT_FALSE(has_table("schema_version"));
  } else {
    EXPECT_FALSE(history_may_exist(at_));
    EXPECT_THROW(open_history(at_, HistoryAccess::kRead), InputError);
    EXPECT_FALSE(fs::exists(at_.file));
  }
}

}  // namespace
}  // namespace inswb::session
