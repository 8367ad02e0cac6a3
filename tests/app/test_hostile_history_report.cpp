// Issue 24, the history and the report tried as a new user would (and as a hostile one): odd
// serials in the database, a read-only database, a unit with thousands of sessions, a report
// written into another folder, result files of the wrong shape or size. Each test failed before
// its fix.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <inswb/app/exit_codes.hpp>
#include <regex>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using testsupport::slurp;

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::source_dir;
using testsupport::write_text;

int sh(const std::string& command) { return std::system(command.c_str()); }

// One recorded session of unit SN-A (an accelerometer calibration), in DIR/h.sqlite.
class HostileHistory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testsupport::temp_dir("hostile_history");
    std::string sc = slurp(source_dir() / "datasets/demo/accel_12pos.yaml");
    sc = std::regex_replace(sc, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
    write_text(dir_ / "accel_12pos.yaml", sc);
    write_text(dir_ / "s.yaml",
               "schema_version: 1\nunit: {serial: SN-A, name: unit a}\nsite: {lat_deg: 23.0293, height_m: 30}\ndate: "
               "2026-01-02\n"
               "stages:\n  accel: {log: {scenario: accel_12pos.yaml}}\n  report: {enabled: false}\n");
    const CliRun r = inswb({"run", (dir_ / "s.yaml").string(), "-o", (dir_ / "out").string(), "--db", db().string()});
    ASSERT_EQ(r.code, kExitOk) << r.err;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path db() const { return dir_ / "h.sqlite"; }
  // Runs SQL on the database with the sqlite3 shell (another tool writing into the history).
  void sql(const std::string& statements) const {
    write_text(dir_ / "q.sql", statements);
    ASSERT_EQ(sh("sqlite3 " + db().string() + " < " + (dir_ / "q.sql").string()), 0) << statements;
  }
  // A copy of session 1 under another serial (an SQL expression), with its stages and figures.
  std::string copy_of_session_1(const std::string& serial_sql) const {
    return "INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, "
           "exit_code)"
           " SELECT " +
           serial_sql +
           ", name, date, operator, recorded_at, session_file, out_dir, inswb_version, exit_code FROM sessions WHERE "
           "id = 1;"
           "INSERT INTO stages SELECT last_insert_rowid(), stage, exit_code, verdict, files FROM stages WHERE "
           "session_id = 1;"
           "INSERT INTO figures SELECT (SELECT MAX(id) FROM sessions), stage, name, unit, value, sigma, bound FROM "
           "figures WHERE session_id = 1;";
  }
  fs::path dir_;
};

bool have_sqlite3_shell() { return sh("command -v sqlite3 > /dev/null 2>&1") == 0; }

// 6. A serial with a NUL in it, and one stored as a BLOB by another tool: the fleet view shows
// every unit (it segfaulted, exit 139), and each is found by its serial.
TEST_F(HostileHistory, SerialsWithANulOrStoredAsABlobAreUnitsOfTheirOwn) {
  if (!have_sqlite3_shell()) GTEST_SKIP() << "needs the sqlite3 shell to write what inswb never writes";
  sql(copy_of_session_1("'SN' || char(0) || 'X'") + copy_of_session_1("CAST('SN-B' AS BLOB)") +
      copy_of_session_1("CAST(X'FF00FE' AS BLOB)"));
  const CliRun all = inswb({"history", "--all", "--db", db().string()});
  ASSERT_EQ(all.code, kExitOk) << all.err;
  EXPECT_THAT(all.out, HasSubstr("fleet: 4 units"));
  EXPECT_THAT(all.out, HasSubstr("unit SN\\x00X (unit a): 1 sessions"));
  EXPECT_THAT(all.out, HasSubstr("unit SN-B (unit a): 1 sessions"));
  EXPECT_THAT(all.out, HasSubstr("unit \\xFF\\x00\\xFE (unit a): 1 sessions"));
  EXPECT_THAT(all.out, HasSubstr("accel.bias_x"));
  const CliRun js = inswb({"history", "--all", "--db", db().string(), "--json"});
  ASSERT_EQ(js.code, kExitOk) << js.err;
  const json units = json::parse(js.out)["units"];
  ASSERT_EQ(units.size(), 4u);
  for (const auto& u : units) EXPECT_EQ(u["sessions"].size(), 1u) << u["serial"];
  const CliRun blob = inswb({"history", "SN-B", "--db", db().string(), "--json"});
  ASSERT_EQ(blob.code, kExitOk) << blob.err;
  EXPECT_TRUE(json::parse(blob.out)["parameters"].contains("accel.bias_x"));
}

// 6. A read opens the database read-only: another user's file, or one on a read-only share, is
// read (it was refused with "attempt to write a readonly database").
TEST_F(HostileHistory, AReadOnlyDatabaseIsRead) {
  if (sh("command -v setpriv > /dev/null 2>&1") != 0 || ::geteuid() != 0)
    GTEST_SKIP() << "needs root and setpriv to read as another user";
  ASSERT_EQ(sh("chmod 0755 " + dir_.string() + " && chmod 0444 " + db().string()), 0);
  const std::string as_nobody =
      "setpriv --reuid=65534 --regid=65534 --clear-groups " + std::string(INSWB_EXE) + " history ";
  const std::string out = (dir_ / "ro.txt").string();
  EXPECT_EQ(sh(as_nobody + "SN-A --db " + db().string() + " > " + out + " 2>&1"), 0) << slurp(out);
  EXPECT_THAT(slurp(out), HasSubstr("unit SN-A (unit a): 1 sessions"));
  EXPECT_EQ(sh(as_nobody + "--all --json --db " + db().string() + " > " + out + " 2>&1"), 0) << slurp(out);
  EXPECT_EQ(json::parse(slurp(out))["units"].size(), 1u);
  // Nothing was written beside it, and a write is still refused with the file's name: the
  // session's stages exit as they do, and its record waits in its folder (docs/history.md).
  EXPECT_FALSE(fs::exists(db().string() + "-shm"));
  fs::create_directories(dir_ / "elsewhere");
  fs::permissions(dir_ / "elsewhere", fs::perms::all);
  EXPECT_EQ(sh("setpriv --reuid=65534 --regid=65534 --clear-groups " + std::string(INSWB_EXE) + " run " +
               (dir_ / "s.yaml").string() + " -o " + (dir_ / "elsewhere").string() + " --db " + db().string() + " > " +
               out + " 2>&1") /
                256,
            kExitOk)
      << slurp(out);
  EXPECT_THAT(slurp(out), HasSubstr("inswb: warning: " + db().string() + ": history: "));
  EXPECT_THAT(slurp(out), HasSubstr("readonly database"));
  EXPECT_THAT(slurp(dir_ / "elsewhere/manifest.json"), HasSubstr("\"unrecorded\""));
}

// 7. The cost of a unit's history grows with its sessions, not with their square. A bench, not a
// timed test: `test_app --gtest_also_run_disabled_tests --gtest_filter='*Bench*'` prints the
// figures docs/sessions.md quotes (INSWB_BENCH_SESSIONS sets the count, default 20000).
TEST_F(HostileHistory, DISABLED_BenchAUnitWithManySessions) {
  if (!have_sqlite3_shell()) GTEST_SKIP() << "needs the sqlite3 shell to fill the database";
  const char* env = std::getenv("INSWB_BENCH_SESSIONS");
  const int n = env ? std::atoi(env) : 20000;
  // n sessions of SN-A, each with its accelerometer stage and its 9 figures, copied in SQL.
  sql("WITH RECURSIVE k(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM k WHERE i < " + std::to_string(n - 1) +
      ") INSERT INTO sessions(serial, name, date, operator, recorded_at, session_file, out_dir, inswb_version, "
      "exit_code)"
      " SELECT serial, name, printf('2025-%02d-%02d', i % 12 + 1, i % 28 + 1), operator, recorded_at, session_file, "
      "out_dir || i, inswb_version,"
      " exit_code FROM sessions, k WHERE id = 1;"
      "INSERT INTO stages SELECT s.id, t.stage, t.exit_code, t.verdict, t.files FROM sessions s, stages t WHERE s.id > "
      "1 AND t.session_id = 1;"
      "INSERT INTO figures SELECT s.id, f.stage, f.name, f.unit, f.value * (1 + 1e-3 * (s.id % 17)), f.sigma, f.bound "
      "FROM sessions s, figures f"
      " WHERE s.id > 1 AND f.session_id = 1;");
  const auto timed = [&](const std::string& what, const std::string& command) {
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = sh(command + " > " + (dir_ / "bench.txt").string() + " 2>&1");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-40s %d sessions: %6.2f s (exit %d)\n", what.c_str(), n, s, rc / 256);
    EXPECT_EQ(rc, 0) << slurp(dir_ / "bench.txt");
  };
  const std::string exe = INSWB_EXE;
  timed("inswb history SN-A", exe + " history SN-A --db " + db().string());
  timed("inswb history SN-A --json", exe + " history SN-A --json --db " + db().string());
  timed("inswb history --all", exe + " history --all --db " + db().string());
  timed("inswb run (unchanged, records nothing)",
        exe + " run " + (dir_ / "s.yaml").string() + " -o " + (dir_ / "out").string() + " --db " + db().string());
}

// A folder of results: an accelerometer calibration of the demo's poses.
class HostileReport : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("DISPLAY");
    dir_ = testsupport::temp_dir("hostile_report");
    ASSERT_EQ(
        inswb({"simulate", (source_dir() / "datasets/demo/accel_12pos.yaml").string(), "-o", (dir_ / "sim").string()})
            .code,
        kExitOk);
    ASSERT_EQ(
        inswb({"calibrate", "accel", (dir_ / "sim/accel_12pos.csv").string(), "--lat", "23", "-o", res().string()})
            .code,
        kExitOk);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path res() const { return dir_ / "res"; }
  fs::path dir_;
};

// 8. `-o OTHER/x.pdf` writes its figures into OTHER/figures beside the user's own files (it
// replaced the folder wholesale).
TEST_F(HostileReport, AReportWrittenIntoAnotherFolderKeepsTheUsersFilesInItsFigures) {
  fs::create_directories(dir_ / "other/figures/mine");
  write_text(dir_ / "other/figures/notes.txt", "my notes\n");
  write_text(dir_ / "other/figures/mine/plot.png", "not the report's");
  write_text(dir_ / "other/figures/calibration_accel_residuals.png", "an older figure of the report");
  const CliRun r = inswb({"report", res().string(), "-o", (dir_ / "other/x.pdf").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(slurp(dir_ / "other/figures/notes.txt"), "my notes\n");
  EXPECT_EQ(slurp(dir_ / "other/figures/mine/plot.png"), "not the report's");
  EXPECT_EQ(slurp(dir_ / "other/figures/calibration_accel_residuals.png").substr(1, 3),
            "PNG");  // the report's own, replaced
  EXPECT_EQ(slurp(dir_ / "other/x.pdf").substr(0, 5), "%PDF-");
  for (const auto& e : fs::directory_iterator(dir_ / "other"))
    EXPECT_EQ(e.path().filename().string().find(".inswb"), std::string::npos) << e.path();
  // A file where the figures' folder would be is refused before rendering.
  fs::create_directories(dir_ / "third");
  write_text(dir_ / "third/figures", "a file");
  const CliRun f = inswb({"report", res().string(), "-o", (dir_ / "third/x.pdf").string()});
  EXPECT_EQ(f.code, kExitBadInput);
  EXPECT_THAT(f.err, HasSubstr("third/figures: is a file"));
}

// A result file of the wrong shape: exit 2 naming the file and the key, before any figure is made.
TEST_F(HostileReport, AResultFileOfTheWrongShapeIsNamedWithItsKeyBeforeRendering) {
  const auto refused = [&](const std::string& file, const json& j, const std::string& why) {
    const fs::path d = dir_ / "bad";
    fs::remove_all(d);
    fs::create_directories(d);
    write_text(d / file, j.dump());
    const auto t0 = std::chrono::steady_clock::now();
    const CliRun r = inswb({"report", d.string()});
    EXPECT_EQ(r.code, kExitBadInput) << file << " " << why << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr((d / file).string() + ": " + why)) << r.err;
    EXPECT_FALSE(fs::exists(d / "figures")) << why;
    EXPECT_FALSE(fs::exists(d / "report.pdf")) << why;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const json accel = json::parse(slurp(res() / "accel_calibration.json"));
  json a = accel;
  a["bias"] = {{"x", 1.0}};
  refused("accel_calibration.json", a, "'bias' must be an array");
  a = accel;
  a["sigma"]["misalignment"] = "small";
  refused("accel_calibration.json", a, "'sigma.misalignment' must be a 3x3 matrix or an object of angles");
  a = accel;
  a["segments_used"][0]["residual_mps2"] = "tiny";
  refused("accel_calibration.json", a, "'segments_used[0].residual_mps2' must be a number");
  a = accel;
  a["provenance"]["inputs"][0]["sha256"] = 5;
  refused("accel_calibration.json", a, "'provenance.inputs[0].sha256' must be a string or null");
  // An alignment whose errors against the reference are an array.
  const json alignment = {{"schema_version", 1},
                          {"roll_deg", 1.0},
                          {"pitch_deg", 2.0},
                          {"yaw_deg", nullptr},
                          {"sigma_deg", json::object()},
                          {"predicted_sigma_deg", json::object()},
                          {"coarse", {{"stop_time_s", 10.0}, {"threshold_deg", 0.1}}},
                          {"fine", json::object()},
                          {"errors_vs_reference", json::array()}};
  refused("alignment.json", alignment, "'errors_vs_reference' must be an object");
  // noise.json: τ that do not increase, and far more τ than any Allan analysis writes.
  json axis = {{"tau_s", {1.0, 2.0, 2.0}},
               {"adev", {1.0, 1.0, 1.0}},
               {"adev_lo", {1.0, 1.0, 1.0}},
               {"adev_hi", {1.0, 1.0, 1.0}},
               {"terms",
                {{"white", {{"identifiable", false}}},
                 {"bias_instability", {{"identifiable", false}}},
                 {"random_walk", {{"identifiable", false}}}}}};
  json noise = {{"schema_version", 1}, {"axes", {{"gyro_x", axis}}}};
  refused("noise.json", noise, "'axes.gyro_x.tau_s[2]' must be larger than the τ before it");
  std::vector<double> many(2000000);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = static_cast<double>(many.size() - i);  // 2 M τ, decreasing
  axis["tau_s"] = many;
  axis["adev"] = axis["adev_lo"] = axis["adev_hi"] = many;
  noise["axes"]["gyro_x"] = axis;
  const double big =
      refused("noise.json", noise, "'axes.gyro_x.tau_s' holds 2000000 values; inswb writes at most 10000");
  EXPECT_LT(big, 60.0) << "refused after parsing, not after rendering (181 s before)";
  std::printf("a noise.json of 2 M tau values (%.0f MB) refused in %.1f s\n",
              static_cast<double>(noise.dump().size()) / 1e6, big);
}

// Single-field mutations of a real calibration file: the report is exit 0 (a value it shows as
// it is) or exit 2 naming the file, never exit 5.
TEST_F(HostileReport, SingleFieldMutationsOfACalibrationAreNeverAnInternalError) {
  const json accel = json::parse(slurp(res() / "accel_calibration.json"));
  std::vector<json::json_pointer> paths;
  const std::function<void(const json&, const json::json_pointer&)> walk = [&](const json& j,
                                                                               const json::json_pointer& at) {
    if (!at.empty()) paths.push_back(at);
    if (j.is_object())
      for (const auto& [k, v] : j.items())
        if (k != "covariance") walk(v, at / k);  // read by nothing the report shows
    if (j.is_array() && j.size() <= 3)
      for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], at / i);
    if (j.is_array() && j.size() > 3) walk(j[0], at / 0);
  };
  walk(accel, json::json_pointer());
  const std::vector<json> kinds = {json(nullptr), json::array(), json::object(), json("x"), json(true)};
  std::size_t refused = 0, rendered = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    json m = accel;
    m[paths[i]] = kinds[i % kinds.size()];
    write_text(res() / "accel_calibration.json", m.dump());
    const CliRun r = inswb({"report", res().string()});
    EXPECT_TRUE(r.code == kExitOk || r.code == kExitBadInput)
        << paths[i].to_string() << " = " << kinds[i % kinds.size()].dump() << ": " << r.err;
    if (r.code == kExitBadInput) {
      EXPECT_THAT(r.err, HasSubstr("accel_calibration.json")) << r.err;
    }
    (r.code == kExitOk ? rendered : refused)++;
  }
  std::printf("%zu mutations: %zu refused (exit 2), %zu rendered\n", paths.size(), refused, rendered);
  EXPECT_GT(refused, 10u);
}

}  // namespace
}  // namespace inswb::app
