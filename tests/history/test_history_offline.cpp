// A history that is not there when a session ends (docs/history.md): the server killed in the
// middle of a session, a role that may not write, a commit whose answer was lost; then `inswb
// history push`, once. And the roles of docs/history.md, created by its own SQL.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <inswb/app/exit_codes.hpp>
#include <inswb/session/history_store.hpp>
#include <inswb/session/manifest.hpp>
#include <inswb/session/run.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "../app/cli_runner.hpp"
#include "commands.hpp"
#include "pg_server.hpp"
#include "session_yaml.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::slurp;
using testsupport::write_text;

// A short session of the demo unit: the 12-pose calibration, then Allan on the demo's static log.
fs::path write_session(const fs::path& dir, const std::string& serial) {
  const fs::path demo = testsupport::source_dir() / "datasets/demo";
  const fs::path file = dir / (serial + ".yaml");
  write_text(file, "schema_version: 1\nunit: {serial: " + serial +
                       ", name: offline unit}\nsite: {lat_deg: 23.0293, height_m: 30}\ndate: 2026-12-20\nstages:\n"
                       "  accel: {log: {scenario: " +
                       (demo / "accel_12pos.yaml").string() + "}}\n  allan: {log: {scenario: " +
                       (demo / "allan_static.yaml").string() + "}}\n  report: {enabled: false}\n");
  return file;
}

// libpq's own password mechanism for the tests' roles: a passfile of mode 0600.
void use_passfile(const fs::path& dir, const std::string& lines) {
  const fs::path f = dir / "pgpass";
  write_text(f, lines);
  ::chmod(f.c_str(), 0600);
  ::setenv("PGPASSFILE", f.c_str(), 1);
}

session::Manifest manifest_of(const fs::path& dir) {
  std::ostringstream ignored;
  return session::load_manifest(dir / "manifest.json", ignored);
}

class Offline : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testsupport::temp_dir("history_offline"); }
  void TearDown() override {
    ::unsetenv("PGPASSFILE");
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

// The server is killed after the session's first stage: the stages all finish (exit 0), the record
// waits in the manifest with libpq's reason, and `inswb history push` records it once the server
// is back, once: a second push, and the session run again, add nothing.
TEST_F(Offline, TheServerKilledInTheMiddleOfASessionThenPushRecordsItOnce) {
  testsupport::PrivatePgCluster cluster(INSWB_PG_CLUSTER_SCRIPT, dir_ / "pg");
  if (!cluster.available()) GTEST_SKIP() << cluster.why();
  const testsupport::PgServer& pg = cluster.server();
  const std::string url = pg.url(pg.admin_user, "postgres");
  const fs::path out = dir_ / "out";
  session::RunOptions options;
  options.history = session::history_location(url);
  int commands = 0;
  const session::StageRunner runner = [&](const std::vector<std::string>& argv, std::ostream& o, std::ostream& e) {
    const int code = detail::run_stage(argv, o, e);
    if (++commands == 1) cluster.kill();  // the accel stage is done; allan and the record are not
    return code;
  };
  std::ostringstream said, errors;
  const int code =
      session::run_session(detail::load_session(write_session(dir_, "OFF-1"), out), out, options, runner, said, errors);
  EXPECT_EQ(code, kExitOk) << errors.str();
  EXPECT_TRUE(fs::exists(out / "noise.json")) << "the stage after the kill ran";
  EXPECT_THAT(errors.str(), HasSubstr("inswb: warning: " + url));
  EXPECT_THAT(errors.str(), HasSubstr("the session is not recorded; its record is kept in"));
  EXPECT_THAT(said.str(), HasSubstr("history: not recorded (kept in the manifest for `inswb history push`)"));
  const session::Manifest waiting = manifest_of(out);
  ASSERT_EQ(waiting.unrecorded.size(), 1u);
  const auto& list = waiting.unrecorded.begin()->second;
  ASSERT_EQ(list.size(), 1u);
  EXPECT_FALSE(list[0].reason.empty());
  EXPECT_EQ(list[0].record["serial"], "OFF-1");
  EXPECT_TRUE(waiting.recorded.empty());
  // Back: pushed, once.
  cluster.restart();
  const CliRun push = inswb({"history", "push", out.string(), "--db", url});
  ASSERT_EQ(push.code, kExitOk) << push.err;
  EXPECT_THAT(push.out, HasSubstr("recorded as session #1 of OFF-1"));
  EXPECT_THAT(push.out, HasSubstr("pushed: 1 recorded, 0 already held"));
  const CliRun twice = inswb({"history", "push", out.string(), "--db", url});
  EXPECT_EQ(twice.code, kExitOk);
  EXPECT_THAT(twice.out, HasSubstr("nothing waits to be recorded"));
  EXPECT_TRUE(manifest_of(out).unrecorded.empty());
  const CliRun rerun = inswb({"run", (dir_ / "OFF-1.yaml").string(), "-o", out.string(), "--db", url});
  EXPECT_EQ(rerun.code, kExitOk) << rerun.err;
  EXPECT_THAT(rerun.out, HasSubstr("history: these results are already recorded"));
  EXPECT_EQ(testsupport::pg_value(pg, "postgres", "SELECT count(*) FROM sessions"), "1");
  const CliRun h = inswb({"history", "OFF-1", "--db", url, "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  const auto j = nlohmann::json::parse(h.out);
  ASSERT_EQ(j["sessions"].size(), 1u);
  EXPECT_EQ(j["parameters"]["accel.bias_x"]["n"], 1) << "the figures of both stages came with the pushed record";
  EXPECT_EQ(j["parameters"]["allan.gyro_x.white"]["n"], 1);
}

// A run killed while the server makes its INSERT wait (another session holds a lock on the table,
// as a scheduler's time limit meets a busy server): its record was kept in the manifest before it
// was sent, so nothing is lost; pushed once the lock is gone, it lands once.
TEST_F(Offline, ARunKilledWhileTheServerHoldsItsRecordLosesNothing) {
  testsupport::PgServer pg;
  INSWB_REQUIRE_PG(pg);
  const std::string db = testsupport::create_pg_database(pg, "killed");
  const std::string url = pg.url(pg.admin_user, db);
  ASSERT_EQ(inswb({"history", "migrate", "--db", url}).code, kExitOk);
  PGconn* holder = PQconnectdb((pg.admin_conninfo() + " dbname=" + db).c_str());
  ASSERT_EQ(PQstatus(holder), CONNECTION_OK) << PQerrorMessage(holder);
  PQclear(PQexec(holder, "BEGIN; LOCK TABLE sessions IN SHARE MODE"));
  const fs::path out = dir_ / "out", pid = dir_ / "pid";
  const std::string run = std::string(INSWB_EXE) + " run " + write_session(dir_, "KILL-1").string() + " -o " +
                          out.string() + " --db " + url + " > " + (dir_ / "log").string() + " 2>&1 & echo $! > " +
                          pid.string();
  ASSERT_EQ(std::system(run.c_str()), 0);
  bool waiting = false;
  for (int i = 0; i < 600 && !waiting; ++i) {  // the stages take a few seconds; then the INSERT waits
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    waiting = slurp(out / "manifest.json").find("the run ended before the history answered") != std::string::npos;
  }
  ASSERT_TRUE(waiting) << slurp(dir_ / "log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // inside its INSERT by now
  ASSERT_EQ(std::system(("kill -9 $(cat " + pid.string() + ")").c_str()), 0);
  // Gone once the kernel has closed its files: its folder lock is free (a big process takes a while).
  const std::string free = "flock -n " + (out / ".inswb-run.lock").string() + " true";
  for (int i = 0; i < 200 && std::system(free.c_str()) != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  PQclear(PQexec(holder, "COMMIT"));
  PQfinish(holder);
  EXPECT_EQ(testsupport::pg_value(pg, db, "SELECT count(*) FROM sessions"), "0");
  const CliRun push = inswb({"history", "push", out.string(), "--db", url});
  ASSERT_EQ(push.code, kExitOk) << push.err;
  EXPECT_THAT(push.out, HasSubstr("pushed: 1 recorded"));
  EXPECT_EQ(inswb({"history", "push", out.string(), "--db", url}).code, kExitOk);
  EXPECT_EQ(testsupport::pg_value(pg, db, "SELECT count(*) FROM sessions"), "1");
}

// A kept record edited by hand into something that is no record is said and left where it is:
// it never keeps the next run's own record from landing (here in a SQLite history whose folder
// could not be made at first).
TEST_F(Offline, AKeptRecordThatIsNoRecordNeverBlocksTheNextOne) {
  write_text(dir_ / "blocker", "a file where the history's folder should be");
  const std::string db = (dir_ / "blocker/h.sqlite").string();
  const fs::path session = write_session(dir_, "BAD-1"), out = dir_ / "out";
  const CliRun first = inswb({"run", session.string(), "-o", out.string(), "--db", db});
  ASSERT_EQ(first.code, kExitOk) << first.err;
  EXPECT_THAT(first.err, HasSubstr("cannot make its folder"));
  nlohmann::json m = read_json(out / "manifest.json");
  ASSERT_EQ(m["unrecorded"].size(), 1u);
  m["unrecorded"].begin()->at(0)["record"].erase("serial");
  write_text(out / "manifest.json", m.dump());
  fs::remove(dir_ / "blocker");
  const CliRun second = inswb({"run", session.string(), "-o", out.string(), "--db", db, "--confidence", "0.90"});
  ASSERT_EQ(second.code, kExitOk) << second.err;
  EXPECT_THAT(second.err, HasSubstr("an unrecorded history record that is not one"));
  EXPECT_THAT(second.out, HasSubstr("history: recorded as session #1 of BAD-1"));
  EXPECT_EQ(read_json(out / "manifest.json")["unrecorded"].begin()->size(), 1u) << "the bad one is left as it is";
}

// The SQL of docs/history.md "Roles", run as a DBA would: the block before `\connect` on the
// cluster, the rest on the new database. The owner migrates once; the writer records (INSERT and
// SELECT only: no DDL); the reader reads and may not write: its record waits, with the server's
// reason, until the writer pushes it, and a commit whose answer was lost is not recorded twice.
TEST_F(Offline, TheRolesOfTheDocsWorkAsTheySay) {
  testsupport::PrivatePgCluster cluster(INSWB_PG_CLUSTER_SCRIPT, dir_ / "pg");
  if (!cluster.available()) GTEST_SKIP() << cluster.why();
  const testsupport::PgServer& pg = cluster.server();
  const std::string doc = slurp(testsupport::source_dir() / "docs/history.md");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(doc, m, std::regex("<!-- roles -->\\s*```sql\\n([\\s\\S]*?)```")))
      << "docs/history.md has no roles block";
  const std::string block = m[1];
  const std::size_t connect = block.find("\\connect lab\n");
  ASSERT_NE(connect, std::string::npos);
  // One statement at a time, as psql sends them (CREATE DATABASE runs outside a transaction).
  const auto run_each = [&](const std::string& db, const std::string& sql) {
    std::string statement;
    std::istringstream lines(sql);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("--", 0) == 0) continue;
      statement += line + "\n";
      if (!line.empty() && line.back() == ';') {
        testsupport::pg_exec(pg, db, statement);
        statement.clear();
      }
    }
    EXPECT_EQ(statement.find_first_not_of(" \n"), std::string::npos) << "a statement without its ';'";
  };
  run_each("postgres", block.substr(0, connect));
  run_each("lab", block.substr(connect + std::string("\\connect lab\n").size()));
  const std::string pw = "127.0.0.1:" + pg.port + ":lab:";
  use_passfile(dir_, pw + "inswb_owner:change-me-owner\n" + pw + "inswb_writer:change-me-writer\n" + pw +
                         "inswb_reader:change-me-reader\n");
  const std::string owner = pg.url("inswb_owner", "lab"), writer = pg.url("inswb_writer", "lab"),
                    reader = pg.url("inswb_reader", "lab");
  // Nobody but the owner makes the tables.
  const CliRun early = inswb({"history", "migrate", "--db", writer});
  EXPECT_EQ(early.code, kExitBadInput);
  EXPECT_THAT(early.err, HasSubstr("permission denied for schema public"));
  EXPECT_THAT(early.err, HasSubstr("the tables' owner runs `inswb history migrate --db …` once"));
  const CliRun migrate = inswb({"history", "migrate", "--db", owner});
  ASSERT_EQ(migrate.code, kExitOk) << migrate.err;
  EXPECT_THAT(migrate.out, HasSubstr("schema version 0 -> 3"));
  // The writer records.
  const CliRun w = inswb({"run", write_session(dir_, "ROLE-1").string(), "-o", (dir_ / "w").string(), "--db", writer});
  ASSERT_EQ(w.code, kExitOk) << w.err;
  EXPECT_THAT(w.out, HasSubstr("history: recorded as session #1 of ROLE-1 in " + writer));
  EXPECT_THAT(w.err, Not(HasSubstr("inswb: warning")));
  // The reader reads; its own session's record waits.
  const CliRun h = inswb({"history", "ROLE-1", "--db", reader, "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  const CliRun r = inswb({"run", (dir_ / "ROLE-1.yaml").string(), "-o", (dir_ / "r").string(), "--db", reader});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.err, HasSubstr("permission denied for table sessions"));
  ASSERT_EQ(manifest_of(dir_ / "r").unrecorded.size(), 1u);
  // A commit that landed but whose answer was lost leaves a folder that still holds the record: a
  // copy of the folder, pushed after the folder itself, finds the record there and adds nothing.
  fs::copy(dir_ / "r", dir_ / "r-copy", fs::copy_options::recursive);
  const CliRun push = inswb({"history", "push", (dir_ / "r").string(), "--db", writer});
  ASSERT_EQ(push.code, kExitOk) << push.err;
  EXPECT_THAT(push.out, HasSubstr("recorded as session #2 of ROLE-1"));
  const CliRun lost = inswb({"history", "push", (dir_ / "r-copy").string(), "--db", writer});
  ASSERT_EQ(lost.code, kExitOk) << lost.err;
  EXPECT_THAT(lost.out, HasSubstr("already held as (nothing added) session #2"));
  EXPECT_EQ(testsupport::pg_value(pg, "lab", "SELECT count(*) FROM sessions"), "2");
  EXPECT_TRUE(manifest_of(dir_ / "r-copy").unrecorded.empty());
  // The reader still may not write, whatever it is given: the writer's tables stay as they are.
  EXPECT_EQ(inswb({"history", "migrate", "--db", reader}).code, kExitOk) << "at version 3 already: no DDL asked";
}

}  // namespace
}  // namespace inswb::app
