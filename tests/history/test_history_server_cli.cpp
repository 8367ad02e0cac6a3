// The shared lab history on a real PostgreSQL 15 as a user meets it (issue 29's bar): eight
// `inswb run` at once into one server, `inswb history` of the unit from it, the tables there and
// no file named after the URL; what a server that is not there, or a password, does to messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <inswb/app/exit_codes.hpp>
#include <inswb/session/history_store.hpp>
#include <regex>
#include <string>

#include "../app/cli_runner.hpp"
#include "pg_server.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::slurp;

// Every name under `dir` that holds `what` (a file named after a URL, in any folder).
std::vector<std::string> names_holding(const fs::path& dir, const std::string& what) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(what) != std::string::npos) out.push_back(e.path().string());
  return out;
}

// The demo's files in `to`, its Allan log simulated with `seed`: another static log of the unit.
fs::path demo_copy(const fs::path& to, int seed) {
  fs::create_directories(to);
  const fs::path demo = testsupport::source_dir() / "datasets/demo";
  for (const auto& e : fs::directory_iterator(demo)) {
    std::string text = slurp(e.path());
    text = std::regex_replace(text, std::regex("\\.\\./\\.\\./devices/"),
                              (testsupport::source_dir() / "devices").string() + "/");
    if (e.path().filename() == "allan_static.yaml")
      text = std::regex_replace(text, std::regex("seed: 105"), "seed: " + std::to_string(seed));
    testsupport::write_text(to / e.path().filename(), text);
  }
  return to / "session.yaml";
}

// One full demo session and seven of its allan stage alone, each on a static log of its own, at
// once, from the working folder where a file named after the URL would land: eight sessions of
// DEMO-001 in the server with the repeatability of every Allan figure over the eight; SQLite stays
// the default without --db. Eight runs of one log are one measurement: counted once.
TEST(HistoryServerBar, EightConcurrentRunsOfTheDemoMeetInOneServer) {
  testsupport::PgServer pg;
  INSWB_REQUIRE_PG(pg);
  const std::string db = testsupport::create_pg_database(pg, "bar");
  const std::string url = pg.url(pg.admin_user, db);
  const fs::path dir = testsupport::temp_dir("history_bar");
  const fs::path session = testsupport::source_dir() / "datasets/demo/session.yaml";
  std::string script = "cd " + dir.string() + "; ";
  for (int i = 0; i < 8; ++i)
    script += std::string(INSWB_EXE) + " run " +
              (i ? demo_copy(dir / ("demo" + std::to_string(i)), 300 + i) : session).string() + " -o out" +
              std::to_string(i) + (i ? " --only allan" : "") + " --db " + url + " > log" + std::to_string(i) +
              " 2>&1 & ";
  script += "wait";
  ASSERT_EQ(std::system(script.c_str()), 0);
  for (int i = 0; i < 8; ++i) {
    const std::string log = slurp(dir / ("log" + std::to_string(i)));
    EXPECT_THAT(log, HasSubstr("session DEMO-001: ok")) << log;
    EXPECT_THAT(log, HasSubstr("history: recorded as session #")) << log;
    EXPECT_THAT(log, HasSubstr("of DEMO-001 in " + url)) << log;
    EXPECT_THAT(log, Not(HasSubstr("inswb: warning"))) << log;
  }
  EXPECT_TRUE(names_holding(dir, "postgres").empty()) << names_holding(dir, "postgres")[0];
  // The tables are in the server, with exactly the eight sessions.
  for (const char* table : {"schema_version", "sessions", "stages", "figures", "stage_confidence"})
    EXPECT_EQ(testsupport::pg_value(pg, db, std::string("SELECT to_regclass('") + table + "') IS NOT NULL"), "t")
        << table;
  EXPECT_EQ(testsupport::pg_value(pg, db, "SELECT count(*) FROM sessions"), "8");
  EXPECT_EQ(testsupport::pg_value(pg, db, "SELECT count(DISTINCT record_key) FROM sessions"), "8");
  EXPECT_EQ(testsupport::pg_value(pg, db, "SELECT max(version) FROM schema_version"), "3");
  const CliRun h = inswb({"history", "DEMO-001", "--db", url, "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  const nlohmann::json j = nlohmann::json::parse(h.out);
  ASSERT_EQ(j["sessions"].size(), 8u);
  // Eight logs of one unit: the white noise scatters by its estimate's own σ alone, so the
  // repeatability over eight is determined with bounds that hold zero (√max(0, s² − σ̄²)).
  const nlohmann::json& white = j["parameters"]["allan.gyro_x.white"];
  EXPECT_EQ(white["n"], 8);
  EXPECT_EQ(white["repeated"], 0);
  ASSERT_FALSE(white["repeatability"].is_null()) << white.dump();
  EXPECT_LE(white["repeatability_lo"].get<double>(), white["repeatability"].get<double>());
  EXPECT_EQ(white["values"].size(), 8u);
  // The same log run again in another folder is the same measurement: its figures count once.
  const CliRun again = inswb({"run", session.string(), "-o", (dir / "again").string(), "--only", "allan", "--db", url});
  ASSERT_EQ(again.code, kExitOk) << again.err;
  const nlohmann::json k = nlohmann::json::parse(inswb({"history", "DEMO-001", "--db", url, "--json"}).out);
  EXPECT_EQ(k["sessions"].size(), 9u);
  EXPECT_EQ(k["parameters"]["allan.gyro_x.white"]["n"], 8);
  EXPECT_EQ(k["parameters"]["allan.gyro_x.white"]["repeated"], 1);
  // The full session's calibration figures are there once (the seven ran allan alone).
  EXPECT_EQ(j["parameters"]["accel.bias_x"]["n"], 1);
  // SQLite is still the default: no --db, no $INSWB_HISTORY_DB.
  const char* had = std::getenv("INSWB_HISTORY_DB");
  const std::string kept = had ? had : "";
  ::unsetenv("INSWB_HISTORY_DB");
  ::setenv("XDG_DATA_HOME", (dir / "xdg").c_str(), 1);
  const CliRun local = inswb({"run", session.string(), "-o", (dir / "local").string(), "--only", "allan"});
  const CliRun read = inswb({"history", "DEMO-001", "--json"});
  ::unsetenv("XDG_DATA_HOME");
  if (had) ::setenv("INSWB_HISTORY_DB", kept.c_str(), 1);
  ASSERT_EQ(local.code, kExitOk) << local.err;
  EXPECT_THAT(local.out, HasSubstr("in " + (dir / "xdg/inswb/history.sqlite").string()));
  ASSERT_EQ(read.code, kExitOk) << read.err;
  EXPECT_EQ(nlohmann::json::parse(read.out)["sessions"].size(), 1u);
  fs::remove_all(dir);
}

// `inswb history` against a server that does not answer fails with libpq's reason, exit 2; so does
// one whose password is wrong, and no message, manifest or result file ever holds a password.
TEST(HistoryServer, AnUnreachableServerOrAWrongPasswordIsExit2WithLibpqsReasonAndNoPassword) {
  testsupport::PgServer pg;
  INSWB_REQUIRE_PG(pg);
  const CliRun down = inswb({"history", "X-1", "--db", "postgresql://inswb:s3cret-down@127.0.0.1:1/lab"});
  EXPECT_EQ(down.code, kExitBadInput);
  EXPECT_THAT(down.err, HasSubstr("connection to server at \"127.0.0.1\", port 1 failed: Connection refused"));
  EXPECT_THAT(down.err, HasSubstr("postgresql://inswb@127.0.0.1:1/lab"));
  const std::string db = testsupport::create_pg_database(pg, "pw");
  testsupport::create_pg_role(pg, "inswb_pw_test", "right-s3cret");
  testsupport::pg_exec(pg, db, "GRANT ALL ON SCHEMA public TO inswb_pw_test");
  const std::string at = "host=127.0.0.1 port=" + pg.port + " dbname=" + db + " user=inswb_pw_test password=";
  const CliRun wrong = inswb({"history", "X-1", "--db", at + "wrong-s3cret"});
  EXPECT_EQ(wrong.code, kExitBadInput);
  EXPECT_THAT(wrong.err, HasSubstr("password authentication failed for user \"inswb_pw_test\""));
  // The right one, in the string (the worst place for it): a session runs and records; nothing
  // it wrote or said holds the password.
  const fs::path dir = testsupport::temp_dir("history_pw");
  const fs::path session = testsupport::source_dir() / "datasets/demo/session.yaml";
  const CliRun run = inswb({"run", session.string(), "-o", (dir / "out").string(), "--only", "allan", "--junit",
                            (dir / "j.xml").string(), "--db", at + "right-s3cret"});
  ASSERT_EQ(run.code, kExitOk) << run.err;
  EXPECT_THAT(run.out, HasSubstr("in postgresql://inswb_pw_test@127.0.0.1:" + pg.port + "/" + db));
  ::setenv("PGPASSWORD", "right-s3cret", 1);  // libpq's own mechanism
  const CliRun read = inswb({"history", "DEMO-001", "--db", pg.url("inswb_pw_test", db)});
  ::unsetenv("PGPASSWORD");
  EXPECT_EQ(read.code, kExitOk) << read.err;
  for (const CliRun* r : {&down, &wrong, &run, &read}) {
    EXPECT_THAT(r->out + r->err, Not(HasSubstr("s3cret")));
  }
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      EXPECT_THAT(slurp(e.path()), Not(HasSubstr("s3cret"))) << e.path();
    }
  // A string libpq cannot read is refused without quoting it (libpq's message would).
  const CliRun bad = inswb({"history", "X-1", "--db", "host=127.0.0.1 password='s3cret"});
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr("not a connection URL or key=value string libpq can read"));
  EXPECT_THAT(bad.err, Not(HasSubstr("s3cret")));
  fs::remove_all(dir);
}

// What names a server and what is refused, without a server: a password's raw '@' or '/' (libpq
// would read part of it as the host or the database), a URL libpq would not read as one (a
// capital, one slash, a space before it: taken for a file, it was a SQLite file named after it),
// and one database under two spellings is one key.
TEST(HistoryLocationNames, APasswordIsNeverPartOfAHostAndOneDatabaseIsOneKey) {
  using session::history_location;
  for (const char* bad : {"postgresql://u:p@ss3cret@127.0.0.1:5432/lab", "postgresql://u:p/ss3cret@127.0.0.1/lab",
                          "host=127.0.0.1 port=p/ss3cret dbname=lab"}) {
    try {
      history_location(bad);
      ADD_FAILURE() << "taken: " << bad;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("percent-encoded")) << bad;
      EXPECT_THAT(e.what(), Not(HasSubstr("s3cret"))) << bad;
    }
  }
  for (const char* near :
       {" postgresql://u@127.0.0.1/lab", "postgresql:/u@127.0.0.1/lab", "PostgreSQL://u@h/lab", "postgres:lab"}) {
    EXPECT_THROW(history_location(near), InputError) << near;
  }
  const auto a = history_location("postgresql://writer@DB.lab:5432/lab");
  const auto b = history_location("host=db.lab port=5432 dbname=lab user=reader");
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.key, "postgresql://db.lab:5432/lab");
  EXPECT_EQ(a.shown, "postgresql://writer@DB.lab:5432/lab");
  ::setenv("PGPORT", "6543", 1);
  const auto c = history_location("postgresql://writer@db.lab/lab");
  ::unsetenv("PGPORT");
  EXPECT_EQ(c.key, "postgresql://db.lab:6543/lab") << "libpq's own default, as it will connect";
  EXPECT_EQ(history_location("postgresql://u:p%40ss@h:1/lab").shown, "postgresql://u@h:1/lab");
  EXPECT_EQ(history_location("lab=1.sqlite").kind, session::HistoryLocation::Kind::kSqlite);
  // What libpq reads rightly stays: an '@' in the query, a percent-encoded user, IPv6, several
  // hosts, a socket folder (its case kept in the key).
  EXPECT_EQ(history_location("postgresql://u@h/db?application_name=me@lab").shown, "postgresql://u@h:5432/db");
  EXPECT_EQ(history_location("postgresql://me%40srv:pw@srv.example.com:5432/lab").shown,
            "postgresql://me@srv@srv.example.com:5432/lab");
  EXPECT_EQ(history_location("postgresql://u@[::1]:5432/db").kind, session::HistoryLocation::Kind::kPostgres);
  EXPECT_EQ(history_location("host=a,b port=1,2 dbname=db").key, "postgresql://a,b:1,2/db");
  EXPECT_EQ(history_location("host=/tmp/PG port=5432 dbname=db").key, "postgresql:///tmp/PG:5432/db");
}

}  // namespace
}  // namespace inswb::app
