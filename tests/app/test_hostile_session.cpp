// Issue 24, the session runner tried as a new user would (and as a hostile one): what --junit,
// -o, the manifest, a second run on the same folder, odd serials and the session file's keys
// must not be able to do. Each test failed before its fix.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/cancel.hpp>
#include <regex>
#include <thread>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using testsupport::count;
using testsupport::slurp;

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::source_dir;
using testsupport::write_text;

// A demo-like unit: an accelerometer stage simulated from the demo's scenario (fast), the others
// added by the tests that need them.
class HostileSession : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testsupport::temp_dir("hostile_session");
    const fs::path demo = source_dir() / "datasets/demo";
    for (const char* f : {"accel_12pos.yaml", "imu500_static.yaml", "evo20m_plan.yaml", "gyro_run_z.yaml",
                          "gyro_run_x.yaml", "gyro_run_y.yaml"}) {
      std::string s = slurp(demo / f);
      s = std::regex_replace(s, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
      write_text(dir_ / f, s);
    }
    write_text(dir_ / "reference.csv", "t,roll,pitch,yaw\n0,1.5,-0.8,75\n");
  }
  void TearDown() override {
    clear_cancel();
    fs::remove_all(dir_);
  }
  std::string head(const std::string& serial = "SN-H") const {
    return "schema_version: 1\nunit: {serial: " + serial +
           ", name: hostile unit, profile: " + (source_dir() / "devices/profiles/imu500.yaml").string() +
           "}\nsite: {lat_deg: 23.0293, lon_deg: 120.2203, height_m: 30}\n";
  }
  // The session file s.yaml with `stages` as given (report off unless they say otherwise).
  fs::path session(const std::string& stages, const std::string& serial = "SN-H") {
    const fs::path p = dir_ / "s.yaml";
    write_text(p, head(serial) + "stages:\n" + stages);
    return p;
  }
  static std::string accel() { return "  accel: {log: {scenario: accel_12pos.yaml}}\n  report: {enabled: false}\n"; }
  CliRun run(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"run", (dir_ / "s.yaml").string(), "-o", (dir_ / "out").string(), "--no-db"};
    args.insert(args.end(), extra.begin(), extra.end());
    return inswb(args);
  }
  fs::path dir_;
};

// 1. --junit onto an input of the session or a result of its own run.
TEST_F(HostileSession, JunitRefusesToOverwriteAnInputOrAResultOfTheRun) {
  write_text(dir_ / "poses.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n");
  session(
      "  accel: {log: poses.csv}\n  align: {log: {scenario: imu500_static.yaml}, reference: reference.csv}\n  report: "
      "{enabled: false}\n");
  const std::string poses = slurp(dir_ / "poses.csv"), yaml = slurp(dir_ / "s.yaml"),
                    ref = slurp(dir_ / "reference.csv");
  for (const fs::path& target :
       {dir_ / "poses.csv", dir_ / "s.yaml", dir_ / "reference.csv", dir_ / "imu500_static.yaml"}) {
    const CliRun r = run({"--junit", target.string()});
    EXPECT_EQ(r.code, kExitBadInput) << target << r.out;
    EXPECT_THAT(r.err, HasSubstr("--junit would overwrite")) << target;
  }
  EXPECT_EQ(slurp(dir_ / "poses.csv"), poses);
  EXPECT_EQ(slurp(dir_ / "s.yaml"), yaml);
  EXPECT_EQ(slurp(dir_ / "reference.csv"), ref);
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing may run before the refusal";
  // The run's own files: the manifest, a stage's result, the simulated log.
  session(accel());
  ASSERT_EQ(run().code, kExitOk);
  const std::string manifest = slurp(dir_ / "out/manifest.json");
  for (const fs::path& target : {dir_ / "out/manifest.json", dir_ / "out/accel_calibration.json",
                                 dir_ / "out/sim/accel_12pos/accel_12pos.csv"}) {
    const CliRun r = run({"--junit", target.string()});
    EXPECT_EQ(r.code, kExitBadInput) << target;
    EXPECT_THAT(r.err, HasSubstr("--junit would overwrite")) << target;
  }
  EXPECT_EQ(slurp(dir_ / "out/manifest.json"), manifest);
  const CliRun db = inswb({"run", (dir_ / "s.yaml").string(), "-o", (dir_ / "out").string(), "--db",
                           (dir_ / "h.sqlite").string(), "--junit", (dir_ / "h.sqlite").string()});
  EXPECT_EQ(db.code, kExitBadInput);
  EXPECT_THAT(db.err, HasSubstr("history database"));
  // A JUnit file in the output folder under its own name is what docs/sessions.md shows.
  const CliRun ok = run({"--junit", (dir_ / "out/junit.xml").string()});
  EXPECT_EQ(ok.code, kExitOk) << ok.err;
  EXPECT_THAT(slurp(dir_ / "out/junit.xml"), HasSubstr("<testsuites"));
}

// 2. An input kept in -o under a result's name is refused before anything runs.
TEST_F(HostileSession, AResultNeverReplacesAnInputKeptInTheOutputFolder) {
  fs::create_directories(dir_ / "out");
  write_text(dir_ / "out/alignment.csv",
             "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n");  // the allan log, named as align's result
  const std::string before = slurp(dir_ / "out/alignment.csv");
  session(
      "  allan: {log: out/alignment.csv}\n  align: {log: {scenario: imu500_static.yaml}}\n  report: {enabled: "
      "false}\n");
  const CliRun r = run();
  EXPECT_EQ(r.code, kExitBadInput) << r.out;
  EXPECT_THAT(r.err, HasSubstr("out/alignment.csv"));
  EXPECT_THAT(r.err, HasSubstr("a log of the allan stage would be replaced by the align stage's result alignment.csv"));
  EXPECT_EQ(slurp(dir_ / "out/alignment.csv"), before);
  EXPECT_FALSE(fs::exists(dir_ / "out/manifest.json"));
  EXPECT_THAT(r.out, Not(HasSubstr("running")));
  // The session file itself in -o as the manifest, and a reference named like a result.
  write_text(dir_ / "out/manifest.json",
             head() + "stages:\n  accel: {log: {scenario: " + (dir_ / "accel_12pos.yaml").string() + "}}\n");
  const CliRun m = inswb({"run", (dir_ / "out/manifest.json").string(), "-o", (dir_ / "out").string(), "--no-db"});
  EXPECT_EQ(m.code, kExitBadInput);
  EXPECT_THAT(m.err, HasSubstr("the session file would be replaced by the session's manifest.json"));
  write_text(dir_ / "out/noise.json", "t,roll,pitch,yaw\n0,1.5,-0.8,75\n");
  session(
      "  allan: {log: {scenario: imu500_static.yaml}}\n  align: {log: {scenario: imu500_static.yaml}, reference: "
      "out/noise.json}\n");
  const CliRun n = run();
  EXPECT_EQ(n.code, kExitBadInput);
  EXPECT_THAT(n.err, HasSubstr("an input of the align stage would be replaced by the allan stage's result noise.json"));
}

// Every path to a value of a JSON document, each container included.
void paths_of(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  out.push_back(at);
  if (j.is_object())
    for (const auto& [k, v] : j.items()) paths_of(v, at / k, out);
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) paths_of(j[i], at / i, out);
}

// 3. A manifest of valid JSON but another shape is "no usable manifest": said, every stage runs.
TEST_F(HostileSession, AManifestOfTheWrongShapeIsReadAsNoManifestUnderEverySingleFieldMutation) {
  session(accel());
  const CliRun first =
      inswb({"run", (dir_ / "s.yaml").string(), "-o", (dir_ / "out").string(), "--db", (dir_ / "h.sqlite").string()});
  ASSERT_EQ(first.code, kExitOk) << first.err;
  const json manifest = json::parse(slurp(dir_ / "out/manifest.json"));
  ASSERT_TRUE(manifest.contains("recorded"));
  std::vector<json::json_pointer> paths;
  paths_of(manifest, json::json_pointer(), paths);
  const std::vector<json> kinds = {json(nullptr), json::array(), json::object(), json(5),
                                   json("x"),     json(true),    json(-1.5)};
  std::size_t runs = 0, warned = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    // Every kind at the top levels (document, its keys, a stage's keys); one kind, in turn, deeper.
    const std::string where = paths[i].to_string();
    const auto depth = static_cast<std::size_t>(std::count(where.begin(), where.end(), '/'));
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      if (depth > 2 && k != i % kinds.size()) continue;
      json mutated = manifest;
      mutated[paths[i]] = kinds[k];
      write_text(dir_ / "out/manifest.json", mutated.dump(2));
      const CliRun r = run();
      ++runs;
      if (where == "/serial" &&
          kinds[k].is_string()) {  // a manifest of another unit: the folder is refused, as it should be
        EXPECT_EQ(r.code, kExitBadInput);
        EXPECT_THAT(r.err, HasSubstr("holds the results of unit x, not SN-H"));
        continue;
      }
      ASSERT_EQ(r.code, kExitOk) << where << " = " << kinds[k].dump() << "\n" << r.err;
      EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << paths[i].to_string();
      warned += r.err.find("not a usable manifest") != std::string::npos;
    }
  }
  EXPECT_GE(runs, 100u);
  EXPECT_GE(warned, 60u);
  std::printf("%zu single-field mutations, %zu of them not a usable manifest\n", runs, warned);
  // What the warning looks like, and a manifest restored by the run that read it.
  write_text(dir_ / "out/manifest.json", "[]");
  const CliRun r = run();
  EXPECT_THAT(r.err, HasSubstr("manifest.json: not a usable manifest (not a JSON object): every stage runs again"));
  EXPECT_THAT(r.out, HasSubstr("accel: running"));
  EXPECT_THAT(run().out, HasSubstr("accel: unchanged"));
}

// 4. One folder, one run at a time.
TEST_F(HostileSession, ASecondRunOnAFolderThatAnotherRunHoldsIsRefused) {
  session(accel());
  ASSERT_EQ(run().code, kExitOk);
  const std::string manifest = slurp(dir_ / "out/manifest.json");
  const int fd = ::open((dir_ / "out/.inswb-run.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0) << "the run must let its lock go when it ends";
  const CliRun r = inswb({"run", (dir_ / "s.yaml").string(), "-o", (dir_ / "out").string(), "--db",
                          (dir_ / "h.sqlite").string(), "--force"});
  ::close(fd);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr((dir_ / "out").string() + ": another inswb run"));
  EXPECT_THAT(r.err, HasSubstr("holds this folder"));
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(slurp(dir_ / "out/manifest.json"), manifest);
  EXPECT_FALSE(fs::exists(dir_ / "h.sqlite")) << "a refused run records nothing";
  EXPECT_EQ(run({"--force"}).code, kExitOk);
}

// Two real processes started together on one folder: one runs, the other is refused; the history
// holds the session once.
TEST_F(HostileSession, TwoConcurrentProcessesOnOneFolderRecordTheSessionOnce) {
  session(accel());
  const std::string cmd = std::string(INSWB_EXE) + " run " + (dir_ / "s.yaml").string() + " -o " +
                          (dir_ / "out").string() + " --db " + (dir_ / "h.sqlite").string();
  ASSERT_EQ(std::system((cmd + " > " + (dir_ / "a.log").string() + " 2>&1 & " + cmd + " > " +
                         (dir_ / "b.log").string() + " 2>&1 & wait")
                            .c_str()),
            0);
  const std::string a = slurp(dir_ / "a.log"), b = slurp(dir_ / "b.log");
  EXPECT_EQ(count(a + b, "history: recorded as session #"), 1u) << a << "\n---\n" << b;
  const CliRun h = inswb({"history", "SN-H", "--db", (dir_ / "h.sqlite").string(), "--json"});
  ASSERT_EQ(h.code, kExitOk) << h.err;
  EXPECT_EQ(json::parse(h.out)["sessions"].size(), 1u);
}

// An XML 1.0 document: UTF-8 throughout and none of the characters it forbids (xmllint checks the
// rest where it is installed).
void expect_well_formed_xml(const fs::path& p) {
  const std::string x = slurp(p);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto c = static_cast<unsigned char>(x[i]);
    EXPECT_FALSE(c < 0x20 && c != '\t' && c != '\n' && c != '\r') << "control byte " << int(c) << " at " << i;
    if (c >= 0x80) {
      const std::size_t n = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
      ASSERT_NE(n, 0u) << "not UTF-8 at " << i;
      for (std::size_t k = 1; k < n; ++k)
        ASSERT_EQ(static_cast<unsigned char>(x[i + k]) & 0xC0, 0x80) << "not UTF-8 at " << i;
      i += n - 1;
    }
  }
  if (std::system("command -v xmllint > /dev/null 2>&1") == 0) {
    EXPECT_EQ(std::system(("xmllint --noout " + p.string()).c_str()), 0) << x;
  }
}

// 5. JUnit from a failure whose message holds a file name of raw bytes; the serial, date and stage
// keys of the session file.
TEST_F(HostileSession, JunitIsWellFormedWhateverTheMessagesHold) {
  const std::string name = std::string("poses\xff\xfe\x01\x1b[31m") + ".csv";  // not UTF-8, a control byte, an escape
  write_text(dir_ / name, "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n0.01,x,0,0,0,0,-9.8\n");
  session("  accel: {log: \"poses\xff\xfe\\x01\\e[31m.csv\"}\n  report: {enabled: false}\n");  // raw bytes, then YAML
                                                                                               // escapes
  const CliRun r = run({"--junit", (dir_ / "j.xml").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  ASSERT_TRUE(fs::exists(dir_ / "j.xml"));
  EXPECT_EQ(count(slurp(dir_ / "j.xml"), "<failure"), 1u);
  expect_well_formed_xml(dir_ / "j.xml");
}

TEST_F(HostileSession, TheSerialIsOneWordOfPrintableUtf8) {
  for (const std::string serial :
       {"\"SN\\0X\"", "\"SN\\nX\"", "\"SN\\rX\"", "\"SN\\eX\"", "\"SN\\tX\"", "SN..X", "\"..\"", "\"SN\\x7fX\""}) {
    session(accel(), serial);
    const CliRun r = run();
    EXPECT_EQ(r.code, kExitBadInput) << serial;
    EXPECT_THAT(r.err, HasSubstr("s.yaml:2:")) << serial << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("'unit.serial'")) << serial;
  }
  // Raw bytes that are not UTF-8.
  session(accel(), std::string("SN\xff\xfe"));
  const CliRun raw = run();
  EXPECT_EQ(raw.code, kExitBadInput);
  EXPECT_THAT(raw.err, HasSubstr("s.yaml:2:"));
  EXPECT_THAT(raw.err, HasSubstr("not UTF-8"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // Printable UTF-8 is a serial.
  session(accel(), "SN-Ω42");
  EXPECT_EQ(run().code, kExitOk);
}

TEST_F(HostileSession, TheDateIsAnIsoCalendarDate) {
  for (const char* date :
       {"yesterday", "2026-13-01", "2026-02-30", "2025-02-29", "16.12.2026", "2026-1-5", "\"2026-12-16\\n\""}) {
    write_text(dir_ / "s.yaml", head() + "date: " + date + "\nstages:\n" + accel());
    const CliRun r = run();
    EXPECT_EQ(r.code, kExitBadInput) << date;
    EXPECT_THAT(r.err, HasSubstr("s.yaml:4:7: 'date' must be a calendar date YYYY-MM-DD")) << date << ": " << r.err;
  }
  write_text(dir_ / "s.yaml", head() + "date: 2024-02-29\nstages:\n" + accel());
  EXPECT_EQ(run().code, kExitOk);
}

TEST_F(HostileSession, ADuplicatedKeyIsRefusedWithItsLine) {
  session("  accel: {log: {scenario: accel_12pos.yaml}}\n  accel: {log: other.csv}\n  report: {enabled: false}\n");
  const CliRun r = run();
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("s.yaml:6:3: duplicated key 'stages.accel' (first at line 5)"));
  write_text(dir_ / "s.yaml", head() + "unit: {serial: B}\nstages:\n" + accel());
  const CliRun u = run();
  EXPECT_EQ(u.code, kExitBadInput);
  EXPECT_THAT(u.err, HasSubstr("s.yaml:4:1: duplicated key 'unit' (first at line 2)"));
}

// 9. Ctrl-C while the align stage aligns: the inspect.json it wrote first goes with it.
TEST_F(HostileSession, CtrlCDuringTheAlignStageLeavesNoInspectJsonBehind) {
  session("  align: {log: {scenario: imu500_static.yaml}}\n  report: {enabled: false}\n");
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!done && std::chrono::steady_clock::now() < until) {
      if (fs::exists(dir_ / "out/inspect.json")) {
        request_cancel();  // what the SIGINT handler does
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const CliRun r = run();
  done = true;
  watcher.join();
  clear_cancel();
  ASSERT_EQ(r.code, kExitInterrupted) << r.out << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/inspect.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out/alignment.json"));
  for (const auto& e : fs::directory_iterator(dir_ / "out"))
    EXPECT_EQ(e.path().filename().string().find(".inswb-prev"), std::string::npos) << e.path();
  // The next run computes the stage whole.
  const CliRun again = run();
  ASSERT_EQ(again.code, kExitOk) << again.err;
  EXPECT_TRUE(fs::exists(dir_ / "out/inspect.json"));
}

// 10. The align stage's options as keys of the session file, each checked at its line.
TEST_F(HostileSession, TheAlignStageTakesTheAlignOptionsAsKeys) {
  session(
      "  align: {log: {scenario: imu500_static.yaml}, cutoff_hz: 2, taps: 301, coarse_window_s: 8, force_heading: "
      "true, window: hamming,\n"
      "          update_rate_hz: 5}\n  report: {enabled: false}\n");
  const CliRun r = run();
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const json o = read_json(dir_ / "out/alignment.json")["provenance"]["options"];
  EXPECT_EQ(o["cutoff_hz"], 2.0);
  EXPECT_EQ(o["taps"], 301);
  EXPECT_EQ(o["window"], "hamming");
  const std::string commands = read_json(dir_ / "out/manifest.json")["stages"]["align"]["commands"].dump();
  EXPECT_THAT(commands, HasSubstr("\"--coarse-window\",\"8\""));
  EXPECT_THAT(commands, HasSubstr("\"--update-rate\",\"5\""));
  EXPECT_THAT(commands, HasSubstr("\"--force-heading\""));
  for (const auto& [key, why] : std::vector<std::pair<std::string, std::string>>{
           {"taps: 300", "'stages.align.taps' must be an odd whole number"},
           {"cutoff_hz: -1", "'stages.align.cutoff_hz' must lie in 0..1e+06 Hz"},
           {"coarse_window_s: 0", "'stages.align.coarse_window_s' must lie in above 0"},
           {"method: magic", "'stages.align.method' is 'magic', not one of"},
           {"grade: military", "'stages.align.grade' is 'military'"},
           {"cutoff: 2", "unknown key 'stages.align.cutoff'"}}) {
    session("  align: {log: {scenario: imu500_static.yaml},\n          " + key + "}\n");
    const CliRun bad = run();
    EXPECT_EQ(bad.code, kExitBadInput) << key;
    EXPECT_THAT(bad.err, HasSubstr("s.yaml:6:")) << key << ": " << bad.err;
    EXPECT_THAT(bad.err, HasSubstr(why)) << key << ": " << bad.err;
  }
}

TEST_F(HostileSession, OnlyAndFromMustSelectAStageOfTheSession) {
  session(accel());
  const CliRun empty = run({"--only", ""});
  EXPECT_EQ(empty.code, kExitBadInput);
  EXPECT_THAT(empty.err, HasSubstr("--only needs a stage name"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  const CliRun absent = run({"--only", "gyro"});
  EXPECT_EQ(absent.code, kExitBadInput);
  EXPECT_THAT(absent.err, HasSubstr("--only gyro: this session has no gyro stage (it has: accel)"));
  EXPECT_THAT(absent.out, Not(HasSubstr("ok")));
  EXPECT_EQ(run({"--from", "align"}).code, kExitBadInput);
  EXPECT_EQ(run({"--from", ""}).code, kExitBadInput);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_EQ(run({"--only", "accel"}).code, kExitOk);
}

TEST_F(HostileSession, SessionErrorsNameTheYamlKeyNotACommandLineFlag) {
  for (const auto& [input, why] : std::vector<std::pair<std::string, std::string>>{
           {"{start_s: 10, end_s: 5}", "'stages.accel.input.end_s' (5 s) must be later than 'start_s' (10 s)"},
           {"{rate_hz: 0}", "'stages.accel.input.rate_hz' must lie in above 0..1e+07 Hz"},
           {"{gyro_unit: furlongs}", "'stages.accel.input.gyro_unit': "},
           {"{format: docx}", "'stages.accel.input.format': "}}) {
    const std::string line = "  accel: {log: {scenario: accel_12pos.yaml}, input: " + input + "}";
    session(line + "\n  report: {enabled: false}\n");
    const std::string key = why.substr(why.find(".input.") + 7, why.find('\'', 1) - why.find(".input.") - 7);
    const std::string at = "s.yaml:5:" + std::to_string(line.find(key + ":") + key.size() + 3) + ": ";
    const CliRun r = run();
    EXPECT_EQ(r.code, kExitBadInput) << input;
    EXPECT_THAT(r.err, HasSubstr(at + why)) << r.err;
    EXPECT_THAT(r.err, Not(HasSubstr("--end"))) << r.err;
  }
}

TEST_F(HostileSession, AlreadyRecordedIsSaidOnlyOfWhatWasRecorded) {
  write_text(dir_ / "broken.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n0.01,x,0,0,0,0,-9.8\n");
  session("  accel: {log: broken.csv}\n  report: {enabled: false}\n");
  const std::vector<std::string> args = {"run",  (dir_ / "s.yaml").string(),  "-o", (dir_ / "out").string(),
                                         "--db", (dir_ / "h.sqlite").string()};
  const CliRun r = inswb(args);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.out, Not(HasSubstr("already recorded")));
  EXPECT_THAT(r.out, HasSubstr("history: nothing recorded"));
  session(accel());
  EXPECT_THAT(inswb(args).out, HasSubstr("history: recorded as session #1"));
  EXPECT_THAT(inswb(args).out, HasSubstr("already recorded"));
}

TEST_F(HostileSession, AGyroPlanWithNoTableAccelerationIsBadInputAtItsLine) {
  std::string plan = slurp(dir_ / "evo20m_plan.yaml");
  plan = std::regex_replace(plan, std::regex("accel_deg_s2: 100"), "accel_deg_s2: 0");
  write_text(dir_ / "evo20m_plan.yaml", plan);
  session(
      "  gyro: {plan: evo20m_plan.yaml, logs: [{scenario: gyro_run_z.yaml}, {scenario: gyro_run_x.yaml}, {scenario: "
      "gyro_run_y.yaml}]}\n"
      "  report: {enabled: false}\n");
  const CliRun r = run();
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_THAT(r.err, HasSubstr("evo20m_plan.yaml:5:15: 'accel_deg_s2' must be a positive angular acceleration"));
}

}  // namespace
}  // namespace inswb::app
