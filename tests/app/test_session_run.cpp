// The session runner's rules (app/session), with a fake stage runner in place of the CLI: which
// stage runs, which is skipped as unchanged, which is blocked, what a failed stage leaves behind,
// and what the history records. The end-to-end CLI tests (test_session_cli.cpp) check that the
// production runner computes what the single commands compute.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/history_store.hpp>
#include <inswb/session/run.hpp>
#include <map>
#include <sstream>

#include "shared_data.hpp"

namespace inswb::session {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testsupport::count;
using testsupport::slurp;
using testsupport::write_text;

// Hand-written result files of the shape inswb writes, with figures the history picks up.
std::string noise_json(double white, const std::string& confidence = "") {
  return R"j({"schema_version": 1, )j" + (confidence.empty() ? "" : "\"confidence\": " + confidence + ", ") +
         R"j("axes": {"gyro_x": {"terms": {)j"
         R"j("white": {"value": )j" +
         std::to_string(white) +
         R"j(, "lo": 1e-6, "hi": 3e-6, "identifiable": true, "unit": "rad/s/sqrt(Hz)"},)j"
         R"j("bias_instability": {"value": 1e-7, "lo": 0, "hi": 2e-7, "identifiable": false, "unit": "rad/s"}}}}})j";
}
std::string alignment_json(double roll_deg) {
  return R"j({"schema_version": 1, "status": "ok", "roll_deg": )j" + std::to_string(roll_deg) +
         R"j(, "pitch_deg": -0.5, "yaw_deg": 90.0, "sigma_deg": {"roll": 0.01, "pitch": 0.01, "yaw": 0.2},)j"
         R"j( "fine": {"gyro_bias": [1e-6, 2e-6, 3e-6], "gyro_bias_sigma": [1e-7, 1e-7, 1e-7]}})j";
}

// Stands in for the CLI: records every command line, and for each subcommand writes the results
// it is told to into the -o folder and returns the exit code it is told to.
struct FakeCli {
  std::vector<std::vector<std::string>> calls;
  std::map<std::string, int> code;                                   // by subcommand; 0 when absent
  std::map<std::string, std::map<std::string, std::string>> writes;  // subcommand -> file -> content

  int operator()(const std::vector<std::string>& argv, std::ostream&, std::ostream& err) {
    calls.push_back(argv);
    const auto o = std::find(argv.begin(), argv.end(), "-o");
    const fs::path dir =
        o != argv.end() && o + 1 != argv.end() ? fs::path(*(o + 1)) : fs::path(argv.at(1));  // report DIR
    for (const auto& [file, text] : writes[argv.front()]) {  // as every inswb command: a new file renamed into place
      write_text(dir / (file + ".tmp"), text);
      fs::rename(dir / (file + ".tmp"), dir / file);
    }
    const int c = code.count(argv.front()) ? code[argv.front()] : 0;
    if (c != 0) err << "inswb: error: " << argv.front() << " failed\n";
    return c;
  }
  std::vector<std::string> commands() const {
    std::vector<std::string> out;
    for (const auto& c : calls) out.push_back(c.front());
    return out;
  }
};

class SessionRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testsupport::temp_dir("session_run");
    out_ = dir_ / "out";
    write_text(dir_ / "static.csv", "t,gx\n0,1\n");
    write_text(dir_ / "align.csv", "t,gx\n0,2\n");
    write_text(dir_ / "session.yaml", "# the runner reads no YAML: the session is built below\n");
    session_.file = dir_ / "session.yaml";
    session_.serial = "SN-1";
    session_.name = "unit";
    SessionStage allan{Stage::kAllan, {{dir_ / "static.csv", {}}}, {}, {}, {"noise.json"}, {}};
    allan.commands
        .emplace_back(std::vector<std::string>{"allan"}, std::vector<std::string>{(dir_ / "static.csv").string()})
        .output(out_.string());
    SessionStage align{Stage::kAlign, {{dir_ / "align.csv", {}}}, {}, {}, {"alignment.json"}, {Stage::kAllan}};
    align.commands
        .emplace_back(std::vector<std::string>{"align"}, std::vector<std::string>{(dir_ / "align.csv").string()})
        .option("--noise", (out_ / "noise.json").string())
        .output(out_.string());
    SessionStage report{Stage::kReport, {}, {}, {}, {"report.pdf"}, {Stage::kAllan, Stage::kAlign}};
    report.commands.emplace_back(std::vector<std::string>{"report"}, std::vector<std::string>{out_.string()});
    session_.stages = {allan, align, report};
    cli_.writes["allan"] = {{"noise.json", noise_json(2e-6)}};
    cli_.writes["align"] = {{"alignment.json", alignment_json(1.0)}};
    cli_.writes["report"] = {{"report.pdf", "%PDF-1.5 fake"}};
    options_.history = session::history_location((dir_ / "history.sqlite").string());
  }

  int run() {
    cli_.calls.clear();
    std::ostringstream out, err;
    const int code = run_session(session_, out_, options_, std::ref(cli_), out, err);
    said_ = out.str();
    errors_ = err.str();
    return code;
  }
  std::vector<HistorySession> history() const {
    return open_sqlite_history(options_.history.file, HistoryAccess::kRead)->sessions("SN-1");
  }

  fs::path dir_, out_;
  Session session_;
  FakeCli cli_;
  RunOptions options_;
  std::string said_, errors_;
};

TEST(CommandLine, OptionsAddedAfterTheOutputStillComeBeforeIt) {
  // The session's unit history is added to the alignment's command line after the parser gave it
  // its -o: the words must read as a user would type them, -o DIR last.
  CommandLine c({"calibrate", "gyro"}, {"a.csv", "b.csv"});
  c.option("--plan", "p.yaml").flag("--robust").output("/out");
  c.option("--unit-history", "/out/unit_history.json");
  EXPECT_THAT(c.argv(), ElementsAre("calibrate", "gyro", "a.csv", "b.csv", "--plan", "p.yaml", "--robust",
                                    "--unit-history", "/out/unit_history.json", "-o", "/out"));
  EXPECT_EQ(c.command(), "calibrate");
}

TEST(Stage, NamesAreTheSessionFilesKeysInRunningOrder) {
  std::vector<std::string> names;
  for (const Stage s : kStages) names.push_back(stage_name(s));
  EXPECT_THAT(names, ElementsAre("accel", "gyro", "thermal", "allan", "align", "export", "report"));
  for (const Stage s : kStages) EXPECT_EQ(stage_from_name(stage_name(s)), s);
  EXPECT_FALSE(stage_from_name("Align"));
  EXPECT_EQ(stage_list(), "accel, gyro, thermal, allan, align, export, report");
}

TEST(WorstExitCode, AnInterruptionOverAFailureOverAFailedSpecOverSuccess) {
  using namespace app;
  EXPECT_EQ(worst_exit_code({}), kExitOk);
  EXPECT_EQ(worst_exit_code({kExitOk, kExitSpecFailed}), kExitSpecFailed);
  EXPECT_EQ(worst_exit_code({kExitSpecFailed, kExitBadInput}), kExitBadInput);  // 4 is not "worse" than 2
  EXPECT_EQ(worst_exit_code({kExitNotEnoughData, kExitBadInput}), kExitNotEnoughData);
  EXPECT_EQ(worst_exit_code({kExitInternal, kExitInterrupted, kExitBadInput}), kExitInterrupted);
}

TEST_F(SessionRunner, RunsEveryStageInOrderThenSkipsThemAllWhenNothingChanged) {
  ASSERT_EQ(run(), app::kExitOk) << errors_;
  EXPECT_THAT(cli_.commands(), ElementsAre("allan", "align", "report"));
  EXPECT_THAT(cli_.calls[1], ElementsAre("align", (dir_ / "align.csv").string(), "--noise",
                                         (out_ / "noise.json").string(), "-o", out_.string()));
  ASSERT_EQ(run(), app::kExitOk) << errors_;
  EXPECT_TRUE(cli_.calls.empty()) << said_;
  EXPECT_EQ(count(said_, ": unchanged since "), 3u) << said_;
}

TEST_F(SessionRunner, AChangedInputRerunsItsStageAndItsReadersOnlyWhenItsResultsChanged) {
  ASSERT_EQ(run(), app::kExitOk);
  // A new log with the same result: the alignment, which reads only the result, stays unchanged.
  write_text(dir_ / "static.csv", "t,gx\n0,1\n1,1\n");
  ASSERT_EQ(run(), app::kExitOk);
  EXPECT_THAT(cli_.commands(), ElementsAre("allan"));
  // A new log with another result: the alignment and the report run again.
  write_text(dir_ / "static.csv", "t,gx\n0,1\n1,1\n2,1\n");
  cli_.writes["allan"] = {{"noise.json", noise_json(2.5e-6)}};
  ASSERT_EQ(run(), app::kExitOk);
  EXPECT_THAT(cli_.commands(), ElementsAre("allan", "align", "report"));
  // A result changed by hand in the folder is not the recorded one: its stage runs again.
  write_text(out_ / "alignment.json", alignment_json(7.0));
  ASSERT_EQ(run(), app::kExitOk);
  EXPECT_THAT(cli_.commands(), ElementsAre("align"));
}

TEST_F(SessionRunner, AFailedStageBlocksTheStagesThatReadItButNotTheReportAndLeavesItsOldResult) {
  ASSERT_EQ(run(), app::kExitOk);
  const std::string good = slurp(out_ / "noise.json");
  write_text(dir_ / "static.csv", "t,gx\n0,9\n");
  cli_.writes["allan"] = {{"noise.json", "{half a file"}};  // written, then the command fails
  cli_.code["allan"] = app::kExitNotEnoughData;
  EXPECT_EQ(run(), app::kExitNotEnoughData);
  // The alignment is blocked; the report, which shows what the folder holds, runs again: its
  // upstream allan stage now has no result.
  EXPECT_THAT(cli_.commands(), ElementsAre("allan", "report"));
  EXPECT_THAT(said_, HasSubstr("[2/3] align: not run: the allan stage failed"));
  EXPECT_EQ(slurp(out_ / "noise.json"), good);  // no half of a stage
  // Once the log is good again, the allan stage runs and everything after it is whole.
  cli_.code.clear();
  cli_.writes["allan"] = {{"noise.json", noise_json(2e-6)}};
  EXPECT_EQ(run(), app::kExitOk);
  // The same result as before the failure: the alignment that read it is still current.
  EXPECT_THAT(cli_.commands(), ElementsAre("allan", "report"));
}

TEST_F(SessionRunner, OnlyAndFromSelectStagesAndNameTheOnesTheSessionLacks) {
  options_.only = Stage::kAlign;
  ASSERT_EQ(run(), app::kExitOk) << errors_;
  EXPECT_THAT(cli_.commands(), ElementsAre("align"));
  EXPECT_THAT(said_, HasSubstr("[1/3] allan: not selected"));
  options_.only.reset();
  options_.from = Stage::kAlign;
  options_.force = true;
  ASSERT_EQ(run(), app::kExitOk);
  EXPECT_THAT(cli_.commands(), ElementsAre("align", "report"));
  options_.from = Stage::kGyro;
  try {
    run();
    FAIL() << "a stage the session does not have was selected";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--from gyro: this session has no gyro stage (it has: allan, align, report)"));
  }
}

TEST_F(SessionRunner, AnInterruptedStageEndsTheSessionAndKeepsWhatFinished) {
  cli_.code["align"] = app::kExitInterrupted;
  EXPECT_EQ(run(), app::kExitInterrupted);
  EXPECT_THAT(cli_.commands(), ElementsAre("allan", "align"));
  EXPECT_FALSE(fs::exists(out_ / "alignment.json"));
  cli_.code.clear();
  EXPECT_EQ(run(), app::kExitOk);
  EXPECT_THAT(cli_.commands(), ElementsAre("align", "report"));  // the allan result was kept
}

TEST_F(SessionRunner, TheHistoryRecordsOnlyWhatChangedSinceTheFolderLastRecorded) {
  ASSERT_EQ(run(), app::kExitOk);
  auto h = history();
  ASSERT_EQ(h.size(), 1u);
  std::vector<std::string> figures;
  for (const auto& f : h[0].figures) figures.push_back(f.stage + "." + f.name);
  // The unresolved bias instability enters as its bound and says so; roll, pitch, yaw, 3 biases.
  EXPECT_THAT(figures, ElementsAre("allan.gyro_x.white", "allan.gyro_x.bias_instability", "align.roll", "align.pitch",
                                   "align.yaw", "align.gyro_bias_x", "align.gyro_bias_y", "align.gyro_bias_z"));
  EXPECT_TRUE(h[0].figures[1].bound_only);
  EXPECT_DOUBLE_EQ(h[0].figures[1].value, 2e-7);
  EXPECT_DOUBLE_EQ(h[0].figures[0].sigma, 1e-6);  // half the 68 % interval [1, 3] µ
  // Nothing changed: not a new measurement, nothing recorded.
  ASSERT_EQ(run(), app::kExitOk);
  EXPECT_THAT(said_, HasSubstr("history: these results are already recorded"));
  EXPECT_EQ(history().size(), 1u);
  // A new alignment alone: a second session holding the alignment's figures only.
  write_text(dir_ / "align.csv", "t,gx\n0,3\n");
  cli_.writes["align"] = {{"alignment.json", alignment_json(2.0)}};
  ASSERT_EQ(run(), app::kExitOk);
  h = history();
  ASSERT_EQ(h.size(), 2u);
  for (const auto& f : h[1].figures) EXPECT_EQ(f.stage, "align") << f.name;
  EXPECT_NEAR(h[1].figures.front().value, 2.0 * M_PI / 180.0, 1e-15);
  // --no-db: neither read nor written.
  options_.record_history = false;
  write_text(dir_ / "align.csv", "t,gx\n0,4\n");
  ASSERT_EQ(run(), app::kExitOk);
  EXPECT_EQ(history().size(), 2u);
}

TEST_F(SessionRunner, AFolderOfAnotherUnitIsRefused) {
  ASSERT_EQ(run(), app::kExitOk);
  session_.serial = "SN-2";
  try {
    run();
    FAIL() << "the folder of SN-1 took SN-2's results";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("this folder holds the results of unit SN-1, not SN-2"));
  }
}

}  // namespace
}  // namespace inswb::session

#include <sqlite3.h>

#include <inswb/calib/confidence.hpp>
#include <inswb/session/junit.hpp>

namespace inswb::session {
namespace {

// Runs SQL on a database file through SQLite itself (another tool, or an older inswb).
void sql(const fs::path& db, const std::string& statements) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.string().c_str(), &h), SQLITE_OK);
  char* msg = nullptr;
  const int rc = sqlite3_exec(h, statements.c_str(), nullptr, nullptr, &msg);
  const std::string why = msg ? msg : "";
  sqlite3_free(msg);
  sqlite3_close(h);
  ASSERT_EQ(rc, SQLITE_OK) << why << "\n" << statements;
}
std::string sql_value(const fs::path& db, const std::string& query) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.string().c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string out = "<no row>";
  if (sqlite3_prepare_v2(h, query.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0) ? sqlite3_column_text(st, 0)
                                                                   : reinterpret_cast<const unsigned char*>(""));
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

// A history as inswb wrote it before the level was kept (schema 1, no revision): one session of
// SN-1 with an allan stage, written by that version's own statements.
void write_revision_1_history(const fs::path& db) {
  sql(db,
      "PRAGMA journal_mode=WAL;"
      "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);"
      "INSERT INTO meta VALUES('schema_version', '1');"
      "CREATE TABLE sessions(id INTEGER PRIMARY KEY AUTOINCREMENT, serial TEXT NOT NULL, name TEXT, date TEXT,"
      " operator TEXT, recorded_at TEXT, session_file TEXT, out_dir TEXT, inswb_version TEXT, exit_code INTEGER);"
      "CREATE INDEX sessions_serial ON sessions(serial);"
      "CREATE TABLE stages(session_id INTEGER REFERENCES sessions(id), stage TEXT, exit_code INTEGER, verdict TEXT,"
      " files TEXT);"
      "CREATE TABLE figures(session_id INTEGER REFERENCES sessions(id), stage TEXT, name TEXT, unit TEXT, value REAL,"
      " sigma REAL, bound INTEGER);"
      "CREATE INDEX stages_session ON stages(session_id);"
      "CREATE INDEX figures_session ON figures(session_id);"
      "INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, "
      "exit_code) VALUES('SN-1', 'unit', '2026-01-01', '', '2026-01-01T00:00:00Z', 's.yaml', '/old', '0.1.0', 0);"
      "INSERT INTO stages VALUES(1, 'allan', 0, 'ok', '{\"noise.json\": \"ab\"}');"
      "INSERT INTO figures VALUES(1, 'allan', 'gyro_x.white', 'rad/s/sqrt(Hz)', 2e-6, 1e-6, 0);");
}

TEST_F(SessionRunner, AnOlderHistoryOpensAndIsUpgradedInOneTransactionAndAnOlderInswbStillWritesIt) {
  write_revision_1_history(options_.history.file);
  // Read as it is: the old session, no level, and the file untouched (a reader writes nothing).
  auto old = open_sqlite_history(options_.history.file, HistoryAccess::kRead)->sessions("SN-1");
  ASSERT_EQ(old.size(), 1u);
  ASSERT_EQ(old[0].stages.size(), 1u);
  EXPECT_FALSE(old[0].stages[0].confidence.has_value());
  EXPECT_EQ(sql_value(options_.history.file, "SELECT count(*) FROM sqlite_master WHERE name = 'stage_confidence'"),
            "0");
  // A session at 95 % recorded into it: the file is upgraded (revision 2, the level's table) and
  // holds both sessions, the old one without a level.
  cli_.writes["allan"] = {{"noise.json", noise_json(2e-6, "0.95")}};
  session_.date = "2026-06-01";  // after the old one: the history lists a unit's sessions by date
  ASSERT_EQ(run(), app::kExitOk) << errors_;
  EXPECT_EQ(sql_value(options_.history.file, "SELECT value FROM meta WHERE key = 'revision'"), "2");
  EXPECT_EQ(sql_value(options_.history.file, "SELECT value FROM meta WHERE key = 'schema_version'"), "1");
  const auto h = history();
  ASSERT_EQ(h.size(), 2u);
  EXPECT_FALSE(h[0].stages[0].confidence.has_value());
  ASSERT_EQ(h[1].stages.size(), 2u);  // allan, align: the history is recorded before the report runs
  EXPECT_EQ(h[1].stages[0].stage, "allan");
  EXPECT_EQ(h[1].stages[0].confidence, 0.95);
  EXPECT_FALSE(h[1].stages[1].confidence.has_value());  // align has no level
  // The history document shows it with the stage.
  const nlohmann::json doc = app::unit_history_json("SN-1", h);
  EXPECT_FALSE(doc["sessions"][0]["stages"][0].contains("confidence"));
  EXPECT_EQ(doc["sessions"][1]["stages"][0]["confidence"], 0.95);
  // The figure's σ stays 1σ: half the 95 % interval [1, 3] µ over z = 1.96.
  EXPECT_NEAR(h[1].figures[0].sigma, 1e-6 / calib::two_sided_z(0.95), 1e-18);
  // An older inswb's statements still land in the upgraded file (its stages table is unchanged).
  sql(options_.history.file,
      "INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, "
      "exit_code) VALUES('SN-1', 'unit', '2026-01-03', '', '2026-01-03T00:00:00Z', 's.yaml', '/older', '0.1.0', 0);"
      "INSERT INTO stages VALUES(last_insert_rowid(), 'allan', 0, 'ok', '{}');");
  EXPECT_EQ(history().size(), 3u);
  // Opened again, an upgraded file is left as it is (the revision never goes down).
  sql(options_.history.file, "UPDATE meta SET value = '3' WHERE key = 'revision';");
  open_sqlite_history(options_.history.file);
  EXPECT_EQ(sql_value(options_.history.file, "SELECT value FROM meta WHERE key = 'revision'"), "3");
}

TEST_F(SessionRunner, AnUpgradeThatFailsHalfWayLeavesTheOlderHistoryAsItWas) {
  // A name the upgrade's index needs is taken (by another tool's table): the upgrade fails after
  // it made the level's table, and the one transaction takes that back too.
  write_revision_1_history(options_.history.file);
  sql(options_.history.file, "CREATE TABLE stage_confidence_session(x);");
  EXPECT_THROW(open_sqlite_history(options_.history.file), InputError);
  EXPECT_EQ(sql_value(options_.history.file, "SELECT count(*) FROM sqlite_master WHERE name = 'stage_confidence'"),
            "0");
  EXPECT_EQ(sql_value(options_.history.file, "SELECT count(*) FROM meta WHERE key = 'revision'"), "0");
  EXPECT_EQ(open_sqlite_history(options_.history.file, HistoryAccess::kRead)->sessions("SN-1").size(), 1u);
}

TEST(Junit, TheTestsuiteCarriesTheLevelAndEverySpecCaseNamesIt) {
  const fs::path dir = testsupport::temp_dir("junit_level");
  SpecOutcomes spec;
  spec.confidence = 0.95;
  spec.lines = {{"gyro_x", "white", "MARGINAL", "IEEE 952 fit", 2e-6, 1e-6, 3e-6, 2.5e-6, 0.95},
                {"gyro_x", "bias_instability", "FAIL", "IEEE 952 fit", 3e-7, 2e-7, 4e-7, 1e-7, 0.95}};
  const std::vector<StageOutcome> stages = {{Stage::kAllan, 0, "", 1.0, StageOutcome::Kind::kRan}};
  write_junit(dir / "j.xml", "SN-1", stages, spec);
  const std::string j = slurp(dir / "j.xml");
  EXPECT_THAT(j, HasSubstr("<properties>\n      <property name=\"confidence\" value=\"0.95\"/>\n    </properties>"));
  EXPECT_LT(j.find("<properties>"), j.find("<testcase "));  // first in the testsuite, as JUnit's schema has it
  EXPECT_THAT(j, HasSubstr("MARGINAL at 95 % confidence: measured 2e-06 [1e-06, 3e-06] (95 % bounds)"));
  EXPECT_THAT(j, HasSubstr("<failure message=\"FAIL at 95 % confidence: measured 3e-07"));
  // The default level as noise.json holds it; no noise.json, no property.
  spec.confidence = calib::kOneSigma;
  write_junit(dir / "j.xml", "SN-1", stages, spec);
  EXPECT_THAT(slurp(dir / "j.xml"), HasSubstr("<property name=\"confidence\" value=\"0.682689492137086\"/>"));
  write_junit(dir / "j.xml", "SN-1", stages, SpecOutcomes{});
  EXPECT_THAT(slurp(dir / "j.xml"), ::testing::Not(HasSubstr("<properties>")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace inswb::session
