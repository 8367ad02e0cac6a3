// `inswb run SESSION.yaml` (docs/sessions.md): the chain of one unit, incremental, with a manifest
// and a JUnit file; on the demo's scenarios, with the report left out to keep it short.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/units.hpp>
#include <regex>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using testsupport::count;
using testsupport::slurp;

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testsupport::source_dir;

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream f(p);
  f << s;
}

class SessionCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testsupport::temp_dir("session_cli");
    const fs::path demo = source_dir() / "datasets/demo";
    for (const char* f : {"accel_12pos.yaml", "gyro_run_z.yaml", "gyro_run_x.yaml", "gyro_run_y.yaml",
                          "imu500_static.yaml", "evo20m_plan.yaml"})
      fs::copy_file(demo / f, dir_ / f);
    // The scenarios name their profile relative to datasets/demo.
    for (const char* f :
         {"accel_12pos.yaml", "gyro_run_z.yaml", "gyro_run_x.yaml", "gyro_run_y.yaml", "imu500_static.yaml"}) {
      std::string s = slurp(dir_ / f);
      s = std::regex_replace(s, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
      write_text(dir_ / f, s);
    }
    write_text(dir_ / "reference.csv", "t,roll,pitch,yaw\n0,1.5,-0.8,75\n");
    write_text(dir_ / "session.yaml",
               "schema_version: 1\n"
               "unit: {serial: SN-7, name: test unit, profile: " +
                   (source_dir() / "devices/profiles/imu500.yaml").string() +
                   "}\n"
                   "site: {lat_deg: 23.0293, lon_deg: 120.2203, height_m: 30}\n"
                   "stages:\n"
                   "  accel: {log: {scenario: accel_12pos.yaml}}\n"
                   "  gyro: {plan: evo20m_plan.yaml, logs: [{scenario: gyro_run_z.yaml}, {scenario: gyro_run_x.yaml}, "
                   "{scenario: gyro_run_y.yaml}]}\n"
                   "  align: {log: {scenario: imu500_static.yaml}, reference: reference.csv}\n"
                   "  report: {enabled: false}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  CliRun run(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "run",     (dir_ / "session.yaml").string(), "-o",   (dir_ / "out").string(),
        "--junit", (dir_ / "j.xml").string(),        "--db", (dir_ / "history.sqlite").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return inswb(args);
  }
  fs::path dir_;
};

TEST_F(SessionCli, FirstRunComputesEveryStageAndAnUnchangedRerunSkipsThemAll) {
  const CliRun first = run();
  ASSERT_EQ(first.code, kExitOk) << first.out << first.err;
  EXPECT_EQ(count(first.out, ": running"), 3u);
  for (const char* f :
       {"accel_calibration.json", "gyro_calibration.json", "inspect.json", "alignment.json", "manifest.json"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir_ / "out/report.pdf"));
  // The chain is the single commands': the gyro fit used the session's accelerometer calibration.
  const auto gyro = read_json(dir_ / "out/gyro_calibration.json");
  EXPECT_EQ(gyro["provenance"]["options"]["accel_calibration"], (dir_ / "out/accel_calibration.json").string());
  const std::string junit = slurp(dir_ / "j.xml");
  EXPECT_EQ(count(junit, "<testcase "), 3u);
  EXPECT_EQ(count(junit, "<failure"), 0u);

  const CliRun again = run();
  ASSERT_EQ(again.code, kExitOk) << again.err;
  EXPECT_EQ(count(again.out, ": skipped"), 3u) << again.out;
  EXPECT_EQ(count(again.out, ": running"), 0u);

  // A changed reference re-runs the alignment only; --force --only re-runs the one stage asked for.
  write_text(dir_ / "reference.csv", "t,roll,pitch,yaw\n0,1.5,-0.8,75.5\n");
  const CliRun changed = run();
  ASSERT_EQ(changed.code, kExitOk) << changed.err;
  EXPECT_THAT(changed.out, HasSubstr("[3/3] align: running"));
  EXPECT_EQ(count(changed.out, ": skipped"), 2u);
  const CliRun forced = run({"--force", "--only", "accel"});
  ASSERT_EQ(forced.code, kExitOk) << forced.err;
  EXPECT_THAT(forced.out, HasSubstr("[1/3] accel: running"));
  EXPECT_THAT(forced.out, HasSubstr("gyro: not selected"));
  // The accelerometer result is the same bytes: the gyro stage that reads it stays unchanged.
  const CliRun after = run();
  EXPECT_EQ(count(after.out, ": skipped"), 3u) << after.out;
  // The history: the first run, then the new alignment alone (the unchanged calibrations are not
  // measured again; the forced accelerometer run gave the same bytes and is not a new session).
  const CliRun h = inswb({"history", "SN-7", "--db", (dir_ / "history.sqlite").string(), "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  const auto hist = nlohmann::json::parse(h.out);
  ASSERT_EQ(hist["sessions"].size(), 2u);
  EXPECT_TRUE(hist["sessions"][0]["figures"].contains("accel.bias_x"));
  for (const auto& [key, f] : hist["sessions"][1]["figures"].items()) EXPECT_EQ(key.rfind("align.", 0), 0u) << key;
  // The new alignment read the same log (only its reference changed): its attitude is the first
  // one's to the last bit, one measurement, counted once.
  EXPECT_EQ(hist["parameters"]["align.yaw"]["n"], 1);
  EXPECT_EQ(hist["parameters"]["align.yaw"]["repeated"], 1);
  EXPECT_EQ(hist["parameters"]["accel.bias_x"]["n"], 1);
}

TEST_F(SessionCli, AFailedStageBlocksWhatNeedsItAndGivesTheSessionItsExitCode) {
  write_text(dir_ / "broken.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n0.01,x,0,0,0,0,-9.8\n");
  std::string s = slurp(dir_ / "session.yaml");
  s = std::regex_replace(s, std::regex("accel: \\{log: \\{scenario: accel_12pos.yaml\\}\\}"),
                         "accel: {log: broken.csv}");
  write_text(dir_ / "session.yaml", s);
  const CliRun r = run();
  EXPECT_EQ(r.code, kExitBadInput) << r.out;
  EXPECT_THAT(r.err, HasSubstr("broken.csv:3"));
  EXPECT_THAT(r.out, HasSubstr("gyro: not run: the accel stage failed"));
  EXPECT_THAT(r.out, HasSubstr("align: not run: the accel stage failed"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("report:")));  // left out by this session file
  const std::string junit = slurp(dir_ / "j.xml");
  EXPECT_EQ(count(junit, "<failure"), 1u);
  EXPECT_EQ(count(junit, "<skipped"), 2u);
}

TEST_F(SessionCli, AllanOnTheCorrectedLogWhenAsked) {
  std::string al = slurp(source_dir() / "datasets/demo/allan_static.yaml");
  al = std::regex_replace(al, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
  al = std::regex_replace(al, std::regex("duration_s: 3600"), "duration_s: 300");
  write_text(dir_ / "allan.yaml", al);
  std::string s = slurp(dir_ / "session.yaml");
  s = std::regex_replace(s, std::regex("  align: .*\n"), "  allan: {log: {scenario: allan.yaml}, corrected: true}\n");
  write_text(dir_ / "session.yaml", s);
  const CliRun r = run();
  ASSERT_EQ(r.code, kExitOk) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("applied 2 calibration(s)"));
  const auto noise = read_json(dir_ / "out/noise.json");
  EXPECT_EQ(noise["provenance"]["inputs"][0]["path"], (dir_ / "out/allan_corrected.csv").string());
  const CliRun again = run();
  EXPECT_EQ(count(again.out, ": skipped"), 3u) << again.out;
}

// `stages.allan.confidence` and `inswb run --confidence` (docs/sessions.md): the level reaches the
// allan stage, changes its fingerprint, and the JUnit file and the history record it.
TEST_F(SessionCli, TheAllanStagesConfidenceFromTheSessionFileOrTheRunIsRecordedEverywhere) {
  std::string al = slurp(source_dir() / "datasets/demo/allan_static.yaml");
  al = std::regex_replace(al, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
  al = std::regex_replace(al, std::regex("duration_s: 3600"), "duration_s: 300");
  write_text(dir_ / "allan.yaml", al);
  const std::string head =
      "schema_version: 1\nunit: {serial: SN-C, profile: " + (source_dir() / "devices/profiles/imu500.yaml").string() +
      "}\nsite: {lat_deg: 23.0293, height_m: 30}\nstages:\n  report: {enabled: false}\n";
  write_text(dir_ / "c.yaml", head + "  allan: {log: {scenario: allan.yaml}, confidence: 0.95}\n");
  const auto run_c = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"run",     (dir_ / "c.yaml").string(), "-o",   (dir_ / "c").string(),
                                     "--junit", (dir_ / "c.xml").string(),  "--db", (dir_ / "c.sqlite").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return inswb(args);
  };
  const CliRun first = run_c({});
  ASSERT_EQ(first.code, kExitOk) << first.out << first.err;
  auto noise = read_json(dir_ / "c/noise.json");
  EXPECT_EQ(noise["confidence"].get<double>(), 0.95);
  ASSERT_FALSE(noise["spec_check"].empty());
  std::string junit = slurp(dir_ / "c.xml");
  EXPECT_THAT(junit, HasSubstr("<property name=\"confidence\" value=\"0.95\"/>"));
  EXPECT_EQ(count(junit, " at 95 % confidence: measured "), noise["spec_check"].size());
  // Unchanged: skipped. The run's --confidence over the file's: a changed command line, run again.
  EXPECT_THAT(run_c({}).out, HasSubstr("allan: unchanged"));
  const CliRun over = run_c({"--confidence", "0.99"});
  ASSERT_EQ(over.code, kExitOk) << over.err;
  EXPECT_THAT(over.out, HasSubstr("allan: running"));
  noise = read_json(dir_ / "c/noise.json");
  EXPECT_EQ(noise["confidence"].get<double>(), 0.99);
  EXPECT_THAT(slurp(dir_ / "c.xml"), HasSubstr("<property name=\"confidence\" value=\"0.99\"/>"));
  // --confidence 0.68 over the file's 0.95: the default level, with no word on the command line.
  ASSERT_EQ(run_c({"--confidence", "0.68"}).code, kExitOk);
  EXPECT_EQ(read_json(dir_ / "c/noise.json")["confidence"].get<double>(), 0.682689492137086);
  // The history: each session's allan stage with its level.
  const CliRun h = inswb({"history", "SN-C", "--db", (dir_ / "c.sqlite").string(), "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  const auto sessions = nlohmann::json::parse(h.out)["sessions"];
  ASSERT_EQ(sessions.size(), 3u);
  std::vector<double> levels;
  for (const auto& s : sessions)
    for (const auto& st : s["stages"])
      if (st["stage"] == "allan") levels.push_back(st["confidence"].get<double>());
  EXPECT_EQ(levels, (std::vector<double>{0.95, 0.99, 0.682689492137086}));
  // Strict: another level is refused at its line, and so is a bad --confidence.
  write_text(dir_ / "c.yaml", head + "  allan: {log: {scenario: allan.yaml}, confidence: 0.8}\n");
  const CliRun bad = run_c({});
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr("c.yaml:6:52: 'stages.allan.confidence' is 0.8, not one of: 0.68, 0.90, 0.95, 0.99"));
  const CliRun bad_flag = run_c({"--confidence", "0.5"});
  EXPECT_EQ(bad_flag.code, kExitBadInput);
  EXPECT_THAT(bad_flag.err, HasSubstr("--confidence '0.5' is not one of: 0.68, 0.90, 0.95, 0.99"));
}

// shared/data's PSINS vehicle log characterized and aligned in one session: the Allan analysis of
// a log with people moving gives a bias instability far above the sensor's, so the heading is not
// observable from it (exit 3 with require_heading, said); with force_heading the level is given and the heading flagged
// with the σ that follows (hundreds of degrees), never a small one.
TEST_F(SessionCli, ARecordedVehicleLogGivesTheLevelAndAnHonestlyUnobservableHeading) {
  INSWB_SHARED_DATA_OR_SKIP(log, "align/psins_lasergyro.imu");
  const std::string base = "schema_version: 1\nunit: {serial: PSINS-1, profile: " +
                           (source_dir() / "devices/profiles/psins_lasergyro.yaml").string() +
                           "}\nstages:\n  allan: {log: " + log.string() +
                           "}\n  report: {enabled: false}\n  align: {log: " + log.string();
  write_text(dir_ / "v.yaml", base + ", require_heading: true}\n");  // levelling alone is exit 0 (docs/alignment.md)
  const CliRun refused = inswb({"run", (dir_ / "v.yaml").string(), "-o", (dir_ / "v").string(), "--no-db"});
  EXPECT_EQ(refused.code, kExitNotEnoughData);
  EXPECT_THAT(refused.err, HasSubstr("heading is not observable"));
  write_text(dir_ / "v.yaml", base + ", force_heading: true}\n");
  const CliRun forced = inswb({"run", (dir_ / "v.yaml").string(), "-o", (dir_ / "v").string(), "--no-db"});
  ASSERT_EQ(forced.code, kExitOk) << forced.err;
  EXPECT_THAT(forced.out, HasSubstr("allan: unchanged"));
  const auto a = read_json(dir_ / "v/alignment.json");
  EXPECT_FALSE(a["heading_observable"].get<bool>());
  EXPECT_GT(a["sigma_deg"]["yaw"].get<double>(), 10.0);  // the bias term alone exceeds the 10° observability limit
  EXPECT_LT(a["sigma_deg"]["roll"].get<double>(), 0.1);
}

std::string gga_line(const std::string& fields) {
  unsigned x = 0;
  for (const char c : fields) x ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", x);
  return "$" + fields + tail;
}

TEST_F(SessionCli, TheSiteFromTheReceiversGgaFileIsUsedRecordedAndFingerprinted) {
  // 23°01.758' N, 120°13.218' E: 20 m above the geoid, the geoid 10 m above the ellipsoid.
  write_text(dir_ / "site.nmea", gga_line("GPGGA,120000.00,2301.7580,N,12013.2180,E,1,10,0.9,20.0,M,10.0,M,,"));
  write_text(dir_ / "g.yaml", "schema_version: 1\nunit: {serial: SN-8, profile: " +
                                  (source_dir() / "devices/profiles/imu500.yaml").string() +
                                  "}\nsite: {from: site.nmea}\nstages:\n  align: {log: {scenario: "
                                  "imu500_static.yaml}}\n  report: {enabled: false}\n");
  const CliRun first = inswb({"run", (dir_ / "g.yaml").string(), "-o", (dir_ / "g").string(), "--no-db"});
  ASSERT_EQ(first.code, kExitOk) << first.err;
  const auto fix = read_json(dir_ / "g/alignment.json")["provenance"]["options"]["site_from_fix"];
  EXPECT_EQ(fix["records"], "GGA");
  EXPECT_NEAR(fix["lat_deg"].get<double>(), 23.0293, 1e-9);
  EXPECT_NEAR(fix["height_m"].get<double>(), 30.0, 1e-9);
  // Another fix in the file is another input: the stage runs again.
  write_text(dir_ / "site.nmea", gga_line("GPGGA,120000.00,2301.7580,N,12013.2180,E,1,10,0.9,20.5,M,10.0,M,,"));
  const CliRun second = inswb({"run", (dir_ / "g.yaml").string(), "-o", (dir_ / "g").string(), "--no-db"});
  ASSERT_EQ(second.code, kExitOk) << second.err;
  EXPECT_THAT(second.out, ::testing::Not(HasSubstr("align: unchanged")));
  EXPECT_NEAR(read_json(dir_ / "g/alignment.json")["provenance"]["options"]["site_from_fix"]["height_m"].get<double>(),
              30.5, 1e-9);
}

TEST_F(SessionCli, SessionFilesAreStrict) {
  write_text(dir_ / "bad.yaml", "schema_version: 1\nunit: {serial: X}\nstages:\n  acel: {log: a.csv}\n");
  const CliRun r = inswb({"run", (dir_ / "bad.yaml").string(), "-o", (dir_ / "o").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:4:3: unknown key 'stages.acel'"));
  write_text(dir_ / "nolog.yaml",
             "schema_version: 1\nunit: {serial: X}\nsite: {lat_deg: 45}\nstages:\n  accel: {log: missing.csv}\n"
             "  report: {enabled: false}\n");
  const CliRun missing = inswb({"run", (dir_ / "nolog.yaml").string(), "-o", (dir_ / "o2").string(), "--no-db"});
  EXPECT_EQ(missing.code, kExitBadInput);
  EXPECT_THAT(missing.err, HasSubstr("missing.csv"));
  EXPECT_THAT(missing.out, HasSubstr("accel: failed (exit 2)"));
  write_text(dir_ / "nokey.yaml", "schema_version: 1\nunit: {serial: X}\nstages:\n  allan: {input: {rate_hz: 100}}\n");
  const CliRun nokey = inswb({"run", (dir_ / "nokey.yaml").string(), "-o", (dir_ / "o3").string(), "--no-db"});
  EXPECT_EQ(nokey.code, kExitBadInput);
  EXPECT_THAT(nokey.err, HasSubstr("missing key 'stages.allan.log'"));
  const CliRun onto =
      inswb({"run", (dir_ / "session.yaml").string(), "-o", (dir_ / "reference.csv").string(), "--no-db"});
  EXPECT_EQ(onto.code, kExitBadInput);
  EXPECT_THAT(onto.err, HasSubstr("reference.csv: is a file, not an output folder"));
  const CliRun only = run({"--only", "allan2"});
  EXPECT_EQ(only.code, kExitBadInput);
  EXPECT_THAT(only.err, HasSubstr("--only 'allan2' is not one of"));
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

}  // namespace
}  // namespace inswb::app

#include <inswb/calib/confidence.hpp>

namespace inswb::app {
namespace {

// Six sessions of one unit whose accelerometers turn on τ = 200 µg apart (the simulator's turn-on
// repeatability, one draw per session), run as six concurrent processes on one history file: all
// six land, and the repeatability the history derives holds τ.
// A postgresql:// URL or a libpq connection string given for the history is a server (docs/history.md),
// never made into a SQLite file at a relative path such as ./postgresql:/inswb@host:5432/lab; any
// other URL is refused by its scheme (exit 2); no password is ever echoed.
TEST(SessionHistory, AUrlOrConnectionStringIsNeverTakenForAFile) {
  const fs::path dir = testsupport::temp_dir("history_url");
  write_text(dir / "s.yaml",
             "schema_version: 1\nunit: {serial: URL-1, name: u}\nsite: {lat_deg: 23}\nstages:\n  allan: {log: "
             "missing.bin}\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);  // where a relative "postgresql:/…" file would land
  const CliRun pg = inswb({"run", (dir / "s.yaml").string(), "-o", (dir / "out").string(), "--db",
                           "postgresql://inswb:s3cret@127.0.0.1:1/lab"});
  const CliRun other = inswb({"history", "URL-1", "--db", "mysql://root:s3cret@db/lab"});
  ::setenv("INSWB_HISTORY_DB", "host=127.0.0.1 port=1 dbname=lab password=s3cret", 1);
  const CliRun keywords = inswb({"history", "URL-1"});
  ::unsetenv("INSWB_HISTORY_DB");
  fs::current_path(cwd);
  EXPECT_EQ(pg.code, kExitBadInput) << "its allan log is missing";
  EXPECT_THAT(pg.err, HasSubstr("missing.bin"));
  EXPECT_EQ(other.code, kExitBadInput);
  EXPECT_THAT(other.err, HasSubstr("--db mysql://…: a URL of no history inswb keeps"));
  EXPECT_EQ(keywords.code, kExitBadInput);
  EXPECT_THAT(keywords.err, HasSubstr("@127.0.0.1:1/lab: history: cannot connect: connection to server"));
  for (const CliRun* r : {&pg, &other, &keywords}) EXPECT_THAT(r->err + r->out, ::testing::Not(HasSubstr("s3cret")));
  EXPECT_FALSE(fs::exists(dir / "postgresql:"));
  EXPECT_FALSE(fs::exists(dir / "mysql:"));
  fs::remove_all(dir);
}

TEST(SessionHistory, ConcurrentRunsOfOneUnitAllLandAndTheRepeatabilityHoldsTheTurnOnSpread) {
  const fs::path dir = testsupport::temp_dir("session_history");
  const double tau_ug = 200.0;  // far above the calibration's own σ (≈ 8 µg)
  std::string script;
  const int sessions = 6;
  for (int i = 0; i < sessions; ++i) {
    std::string sc = slurp(source_dir() / "datasets/demo/accel_12pos.yaml");
    sc = std::regex_replace(sc, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
    sc = std::regex_replace(sc, std::regex("seed: 101"), "seed: " + std::to_string(300 + i));
    // The demo's own noise block (a quieter unit than its sheet) gains the turn-on spread.
    const auto accel = sc.find("  accel: {vrw_mps_rth:");
    ASSERT_NE(accel, std::string::npos) << "the demo scenario has no accel noise line";
    sc.insert(sc.find('}', accel), ", turn_on_ug: " + std::to_string(tau_ug));
    const std::string n = std::to_string(i);
    write_text(dir / ("poses" + n + ".yaml"), sc);
    write_text(dir / ("s" + n + ".yaml"),
               "schema_version: 1\nunit: {serial: RPT-1, name: repeat unit}\nsite: {lat_deg: 23.0293, height_m: 30}\n"
               "date: 2026-01-0" +
                   std::to_string(i + 1) + "\nstages:\n  accel: {log: {scenario: poses" + n +
                   ".yaml}}\n"
                   "  report: {enabled: false}\n");
    script += std::string(INSWB_EXE) + " run " + (dir / ("s" + n + ".yaml")).string() + " -o " +
              (dir / ("out" + n)).string() + " --db " + (dir / "h.sqlite").string() + " > " +
              (dir / ("log" + n)).string() + " 2>&1 & ";
  }
  script += "wait";
  ASSERT_EQ(std::system(script.c_str()), 0);
  for (int i = 0; i < sessions; ++i)
    EXPECT_THAT(slurp(dir / ("log" + std::to_string(i))), HasSubstr("history: recorded as session #")) << i;
  const CliRun h = inswb({"history", "RPT-1", "--db", (dir / "h.sqlite").string(), "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  const nlohmann::json j = nlohmann::json::parse(h.out);
  ASSERT_EQ(j["sessions"].size(), static_cast<std::size_t>(sessions));
  const nlohmann::json& bx = j["parameters"]["accel.bias_x"];
  ASSERT_EQ(bx["n"], sessions);
  const double tau = units::ug_to_mps2(tau_ug);
  const double r = bx["repeatability"].get<double>(), lo = bx["repeatability_lo"].get<double>(),
               hi = bx["repeatability_hi"].get<double>();
  EXPECT_LE(lo, r);
  EXPECT_LE(r, hi);
  // A 99.9 % χ²(5) interval around the estimate must hold τ (a 68 % one would fail one run in three).
  const double dof = sessions - 1;
  EXPECT_GT(tau, r * std::sqrt(dof / calib::chi2_quantile(0.9995, dof)));
  EXPECT_LT(tau, r * std::sqrt(dof / calib::chi2_quantile(0.0005, dof)));
  // The calibrated biases are the error model's 150 µg plus each session's drawn turn-on bias
  // (truth.json), within a few σ of the calibration.
  std::vector<double> recorded = bx["values"].get<std::vector<double>>(), truth;
  for (int i = 0; i < sessions; ++i) {
    const auto t = read_json(dir / ("out" + std::to_string(i)) / "sim" / ("poses" + std::to_string(i)) / "truth.json");
    truth.push_back(units::ug_to_mps2(150.0) + t["turn_on_bias"]["accel_mps2"][0].get<double>());
  }
  std::sort(recorded.begin(), recorded.end());
  std::sort(truth.begin(), truth.end());
  for (int i = 0; i < sessions; ++i)
    EXPECT_NEAR(recorded[static_cast<std::size_t>(i)], truth[static_cast<std::size_t>(i)], units::ug_to_mps2(40.0));
  // A seventh session of the unit aligns with the accelerometer prior from the six before it.
  std::string al = slurp(source_dir() / "datasets/demo/imu500_static.yaml");
  al = std::regex_replace(al, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
  al = std::regex_replace(al, std::regex("duration_s: 600"), "duration_s: 120");
  write_text(dir / "align.yaml", al);
  write_text(dir / "s6.yaml", "schema_version: 1\nunit: {serial: RPT-1, name: repeat unit, profile: " +
                                  (source_dir() / "devices/profiles/imu500.yaml").string() +
                                  "}\nsite: {lat_deg: 23.0293, height_m: 30}\ndate: 2026-01-07\nstages:\n  accel: "
                                  "{log: {scenario: poses0.yaml}}\n"
                                  "  align: {log: {scenario: align.yaml}}\n  report: {enabled: false}\n");
  const CliRun seventh =
      inswb({"run", (dir / "s6.yaml").string(), "-o", (dir / "out6").string(), "--db", (dir / "h.sqlite").string()});
  ASSERT_EQ(seventh.code, kExitOk) << seventh.out << seventh.err;
  const auto alignment = read_json(dir / "out6/alignment.json");
  EXPECT_THAT(alignment["model_sources"]["accel_bias_prior"].get<std::string>(),
              HasSubstr("over 6 sessions (history)"));
  EXPECT_THAT(alignment["model_sources"]["gyro_bias_prior"].get<std::string>(),
              ::testing::Not(HasSubstr("history")));  // no gyro calibrations in it
  const CliRun again =
      inswb({"run", (dir / "s6.yaml").string(), "-o", (dir / "out6").string(), "--db", (dir / "h.sqlite").string()});
  EXPECT_EQ(count(again.out, ": skipped"), 2u)
      << "recording the seventh session must not change what its own alignment read";
  // The report's unit-history page, from the history as `inswb history --json` gives it.
  write_text(dir / "out6/history.json", inswb({"history", "RPT-1", "--db", (dir / "h.sqlite").string(), "--json"}).out);
  ::unsetenv("DISPLAY");
  const CliRun report = inswb({"report", (dir / "out6").string()});
  ASSERT_EQ(report.code, kExitOk) << report.err;
  EXPECT_THAT(report.out, ::testing::Not(HasSubstr("unit history")));  // not left out
  const std::string png = slurp(dir / "out6/figures/history_accel_bias.png");
  ASSERT_GT(png.size(), 5000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const CliRun fleet = inswb({"history", "--all", "--db", (dir / "h.sqlite").string()});
  EXPECT_EQ(fleet.code, kExitOk);
  EXPECT_THAT(fleet.out, HasSubstr("fleet: 1 units"));
  EXPECT_EQ(inswb({"history", "NOPE", "--db", (dir / "h.sqlite").string()}).code, kExitBadInput);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app
