// The bad-input table (issue "Foreign data"): for each case the command, the exit code, a fragment
// of the message, and that neither the output folder nor any input changed. Then the foreign
// shapes that must be read rather than refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/units.hpp>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using testsupport::slurp;

using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::write_text;
namespace fs = std::filesystem;

// Every file below `dir` with its bytes (size and time for the large ones): what "unchanged" means.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const bool large = e.file_size() > (64u << 20);
    m[fs::relative(e.path(), dir).string()] =
        large ? std::to_string(e.file_size()) + "@" + std::to_string(e.last_write_time().time_since_epoch().count())
              : slurp(e.path());
  }
  return m;
}

// The base log's data lines rewritten column by column (0 = t, 1..3 = gyro, 4..6 = accel).
void rewrite(const fs::path& from, const fs::path& to, const std::string& header,
             const std::function<std::string(int, const std::string&)>& cell, char sep = ',', bool drop_time = false) {
  std::ifstream in(from);
  std::ofstream out(to);
  if (!header.empty()) out << header << '\n';
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::stringstream ss(line);
    std::string c;
    for (int i = 0; std::getline(ss, c, ','); ++i) {
      if (drop_time && i == 0) continue;
      out << (i > (drop_time ? 1 : 0) ? std::string(1, sep) : "") << cell(i, c);
    }
    out << '\n';
  }
}

std::string scaled(const std::string& c, double k) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", std::stod(c) * k);
  return b;
}

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("bad_input");
    // 60 s of the IMU500 at rest, 100 Hz, at 23° N, the base of every variant.
    write_text(dir_ / "s.yaml",
               "schema_version: 1\nseed: 4\nrate_hz: 100\nprofile: " + profile() +
                   "\nsite: {lat_deg: 23.0, h_m: 30}\noutput: {file: base.csv}\n"
                   "motion: {kind: static, duration_s: 60, attitude_deg: {roll: 2, pitch: -1, yaw: 40}}\n");
    ASSERT_EQ(inswb({"simulate", (dir_ / "s.yaml").string(), "-o", (dir_ / "sim").string()}).code, kExitOk);
    const fs::path base = dir_ / "sim/base.csv";
    const std::string hdr = "t,gx,gy,gz,ax,ay,az";
    rewrite(base, dir_ / "plain.csv", hdr, [](int, const std::string& c) { return c; });
    rewrite(base, dir_ / "g_as_si.csv", hdr,
            [](int i, const std::string& c) { return i >= 4 ? scaled(c, 1.0 / units::kStandardGravity) : c; });
    rewrite(base, dir_ / "degs_as_rads.csv", hdr,
            [](int i, const std::string& c) { return i >= 1 && i <= 3 ? scaled(c, units::kRadToDeg) : c; });
    rewrite(base, dir_ / "ms_as_s.csv", hdr, [](int i, const std::string& c) { return i == 0 ? scaled(c, 1e3) : c; });
    // Every channel stuck, at values that pass the unit checks (no rotation, gravity on z).
    rewrite(base, dir_ / "stuck.csv", hdr, [](int i, const std::string& c) {
      return i == 0 ? c : i == 6 ? std::string("-9.79") : std::string("0");
    });
    rewrite(
        base, dir_ / "no_time.csv", "gx,gy,gz,ax,ay,az", [](int, const std::string& c) { return c; }, ',', true);
    std::string no_t = slurp(dir_ / "no_time.csv");
    {  // the time column dropped, as a headerless file
      std::ofstream out(dir_ / "notime_body.csv");
      std::stringstream ss(no_t);
      std::string line;
      std::getline(ss, line);
      while (std::getline(ss, line)) out << line << '\n';
    }
    rewrite(
        base, dir_ / "semicolon.txt", "", [](int, const std::string& c) { return c; }, ';');
    rewrite(
        base, dir_ / "tabs.txt", "", [](int, const std::string& c) { return c; }, '\t');
    rewrite(
        base, dir_ / "commas.txt", "", [](int, const std::string& c) { return c; }, ',');
    write_text(dir_ / "bom.csv", "\xEF\xBB\xBF" + slurp(dir_ / "plain.csv"));
    write_text(dir_ / "overflow.csv",
               "t[ns],gx,gy,gz,ax,ay,az\n-9000000000000000000,0,0,0,0,0,-9.8\n9000000000000000000,0,0,0,0,0,-9.8\n");
    write_text(dir_ / "psins_95.imu",
               "% PSINS SIMU\n0 0 0 0 0 0\n95 0 0 0 10 9.79\n0.01 0.01 0.01 1 1 1\n1 2 3 4 5 6\n1 2 3 4 5 6\n");
    {  // a 2 GB sparse file of NUL bytes
      std::ofstream(dir_ / "sparse.csv").close();
      fs::resize_file(dir_ / "sparse.csv", 2ull << 30);
    }
    write_text(dir_ / "long_line.csv", "t,gx\n" + std::string(20'000'000, '1') + "\n");
    write_text(dir_ / "cal_overflow.json",
               "{\"schema_version\": 1, \"sensor\": \"accelerometer\", \"bias\": [1e400, 0, 0]}");
    write_text(dir_ / "empty_file.yaml",
               "schema_version: 1\nseed: 1\nrate_hz: 100\nsite: {lat_deg: 0}\noutput: {file: \"\"}\n"
               "motion: {kind: static, duration_s: 1}\n");
    write_text(
        dir_ / "huge.yaml",
        "schema_version: 1\nseed: 1\nrate_hz: 100\nsite: {lat_deg: 0}\nmotion: {kind: static, duration_s: 1e12}\n");
    const std::string plan_head =
        "schema_version: 1\nruns:\n  - name: z\n    mounting: {up: -z, toward_zero: x}\n    segments:\n      - "
        "{static_s: 10}\n";
    write_text(dir_ / "plan_rate0.yaml", plan_head + "      - {rate_deg_s: 0, hold_s: 10}\n");
    write_text(dir_ / "plan_neghold.yaml", plan_head + "      - {rate_deg_s: 10, hold_s: -5}\n");
    // Earlier results in the output folder: every failing case must leave them as they are.
    ASSERT_EQ(inswb({"allan", (dir_ / "plain.csv").string(), "-o", (dir_ / "results").string()}).code, kExitOk);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string profile() { return (testsupport::source_dir() / "devices/profiles/imu500.yaml").string(); }
  static std::string p(const char* name) { return (dir_ / name).string(); }
  static fs::path dir_;
};
fs::path BadInput::dir_;

struct Case {
  const char* name;
  std::vector<std::string> args;  // "@x" is dir_/x
  int code;
  const char* fragment;
};

TEST_F(BadInput, EveryCaseExitsAsDocumentedNamesTheProblemAndChangesNothing) {
  const std::string site[] = {"--lat", "23", "--height", "30"};
  const std::vector<Case> cases = {
      {"stuck channels everywhere",
       {"allan", "@stuck.csv", "-o", "@results"},
       kExitNotEnoughData,
       "every channel is stuck"},
      {"time stamps 18e9 s apart", {"inspect", "@overflow.csv"}, kExitBadInput, "corrupted time stamp"},
      {"deg/s read as rad/s (align)",
       {"align", "@degs_as_rads.csv", "--profile", profile(), site[0], site[1], "-o", "@results"},
       kExitBadInput,
       "deg/s read as rad/s (use --gyro-unit deg/s)"},
      {"g read as m/s^2 (calibrate accel --plan)",
       {"calibrate", "accel", "@g_as_si.csv", "--plan",
        (testsupport::source_dir() / "datasets/plans/ferraris_6pose.yaml").string(), site[0], site[1], "-o",
        "@results"},
       kExitBadInput,
       "g read as m/s^2 (use --accel-unit g)"},
      {"milliseconds read as seconds (allan)",
       {"allan", "@ms_as_s.csv", "-o", "@results"},
       kExitBadInput,
       "milliseconds read as seconds"},
      {"milliseconds read as seconds (calibrate)",
       {"calibrate", "accel", "@ms_as_s.csv", site[0], site[1], "-o", "@results"},
       kExitBadInput,
       "milliseconds read as seconds"},
      {"allan into its input",
       {"allan", "@plain.csv", "-o", "@plain.csv"},
       kExitBadInput,
       "is a file, not an output folder"},
      {"inspect into its input",
       {"inspect", "@plain.csv", "-o", "@plain.csv"},
       kExitBadInput,
       "is a file, not an output folder"},
      {"apply onto its input",
       {"apply", "@plain.csv", "--calibration", "@cal_overflow.json", "-o", "@plain.csv"},
       kExitBadInput,
       "would replace the input"},
      {"JSON number out of range",
       {"apply", "@plain.csv", "--calibration", "@cal_overflow.json", "-o", "@results/x.csv"},
       kExitBadInput,
       "number overflow"},
      {"a folder as a file",
       {"apply", "@plain.csv", "--calibration", "@results", "-o", "@results/x.csv"},
       kExitBadInput,
       "is a folder"},
      {"a folder as a profile", {"inspect", "@plain.csv", "--profile", "@results"}, kExitBadInput, "is a folder"},
      {"scenario output.file empty", {"simulate", "@empty_file.yaml", "-o", "@results"}, kExitBadInput, "output.file"},
      {"scenario of 1e12 s", {"simulate", "@huge.yaml", "-o", "@results"}, kExitBadInput, "2^30"},
      {"plan with a zero rate",
       {"calibrate", "gyro", "@plain.csv", "--plan", "@plan_rate0.yaml", site[0], site[1], "-o", "@results"},
       kExitBadInput,
       "rate_deg_s"},
      {"plan with a negative hold",
       {"calibrate", "gyro", "@plain.csv", "--plan", "@plan_neghold.yaml", site[0], site[1], "-o", "@results"},
       kExitBadInput,
       "hold_s"},
      {"report into a missing folder", {"report", "@results", "-o", "@missing/r.pdf"}, kExitBadInput, "does not exist"},
      {"report with an unknown backend", {"report", "@results", "--backend", "vulkan"}, kExitBadInput, "--backend"},
      {"--taps -1",
       {"align", "@plain.csv", "--profile", profile(), site[0], site[1], "--taps", "-1", "-o", "@results"},
       kExitBadInput,
       "--taps"},
      {"--rate 0", {"inspect", "@no_time.csv", "--rate", "0"}, kExitBadInput, "--rate"},
      {"--threshold -3",
       {"calibrate", "accel", "@plain.csv", site[0], site[1], "--threshold", "-3", "-o", "@results"},
       kExitBadInput,
       "--threshold"},
      {"--guard -1",
       {"calibrate", "gyro", "@plain.csv", "--plan", "@plan_rate0.yaml", site[0], site[1], "--guard", "-1", "-o",
        "@results"},
       kExitBadInput,
       "--guard"},
      {"--window 0", {"inspect", "@plain.csv", "--window", "0"}, kExitBadInput, "--window"},
      {"--grade unknown",
       {"align", "@plain.csv", site[0], site[1], "--grade", "military", "-o", "@results"},
       kExitBadInput,
       "--grade"},
      {"2 GB of NUL bytes as CSV", {"inspect", "@sparse.csv", "--format", "csv"}, kExitBadInput, "not a text log"},
      {"2 GB of NUL bytes", {"inspect", "@sparse.csv"}, kExitBadInput, "binary file"},
      {"a 20 MB line", {"inspect", "@long_line.csv"}, kExitBadInput, "line longer than"},
      {"PSINS header latitude 95", {"inspect", "@psins_95.imu"}, kExitBadInput, "latitude"},
      {"numbers with no header", {"inspect", "@commas.txt"}, kExitBadInput, "give --columns"},
  };
  const auto inputs_before = snapshot(dir_);
  for (const Case& c : cases) {
    std::vector<std::string> args;
    for (const auto& a : c.args) args.push_back(a.size() > 1 && a[0] == '@' ? p(a.c_str() + 1) : a);
    const auto results_before = snapshot(dir_ / "results");
    const CliRun r = inswb(args);
    EXPECT_EQ(r.code, c.code) << c.name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.fragment)) << c.name;
    EXPECT_LT(r.err.size(), 2000u) << c.name << ": messages quote at most a little of the input";
    EXPECT_EQ(snapshot(dir_ / "results"), results_before) << c.name << " wrote into the output folder";
    EXPECT_FALSE(fs::exists(dir_ / "missing")) << c.name;
  }
  EXPECT_EQ(snapshot(dir_), inputs_before) << "an input (or the folder) changed";
}

TEST_F(BadInput, ForeignShapesAreReadAsTheSameSamples) {
  const CliRun ref = inswb({"inspect", p("plain.csv"), "--json"});
  ASSERT_EQ(ref.code, kExitOk) << ref.err;
  const auto n_samples = nlohmann::json::parse(ref.out)["n_samples"];
  const std::vector<std::vector<std::string>> variants = {
      {"inspect", p("bom.csv"), "--json"},
      {"inspect", p("semicolon.txt"), "--columns", "t,gx,gy,gz,ax,ay,az", "--json"},
      {"inspect", p("tabs.txt"), "--columns", "t,gx,gy,gz,ax,ay,az", "--json"},
      {"inspect", p("commas.txt"), "--columns", "t,gx,gy,gz,ax,ay,az", "--json"},
      {"inspect", p("no_time.csv"), "--rate", "100", "--json"},
      {"inspect", p("notime_body.csv"), "--columns", "gx,gy,gz,ax,ay,az", "--rate", "100", "--json"},
  };
  for (const auto& v : variants) {
    const CliRun r = inswb(v);
    ASSERT_EQ(r.code, kExitOk) << v[1] << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["n_samples"], n_samples) << v[1];
  }
}

TEST_F(BadInput, StartAndEndWorkOnALogTimedByRate) {
  const CliRun r = inswb({"inspect", p("no_time.csv"), "--rate", "100", "--start", "10", "--end", "20", "--json"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["n_samples"].get<int>(), 1001);  // 10.00 s to 20.00 s inclusive at 100 Hz
  const CliRun a = inswb({"allan", p("no_time.csv"), "--rate", "100", "--start", "5", "-o", p("allan_window")});
  EXPECT_EQ(a.code, kExitOk) << a.err;
}

TEST_F(BadInput, AStuckAxisIsAFindingNotACrash) {
  // One dead gyro in an otherwise good log: the other five axes are characterized.
  rewrite(dir_ / "sim/base.csv", dir_ / "one_stuck.csv", "t,gx,gy,gz,ax,ay,az",
          [](int i, const std::string& c) { return i == 3 ? std::string("0") : c; });
  const CliRun r = inswb({"allan", p("one_stuck.csv"), "-o", p("one_stuck_out")});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("gyro_z: stuck"));
  const auto j = read_json(dir_ / "one_stuck_out/noise.json");
  EXPECT_EQ(j["data_check"]["stuck_channels"], nlohmann::json::array({"gyro_z"}));
  EXPECT_FALSE(j["axes"].contains("gyro_z"));
  EXPECT_TRUE(j["axes"].contains("gyro_x"));
}

TEST_F(BadInput, ForceComputesAndTheResultSaysSo) {
  const CliRun r = inswb({"allan", p("ms_as_s.csv"), "--force", "-o", p("forced")});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--force overrides"));
  const auto j = read_json(dir_ / "forced/noise.json");
  EXPECT_EQ(j["input_checks"]["status"], "overridden");
  EXPECT_EQ(j["input_checks"]["findings"][0]["check"], "time_units");
}

// Issue 24: a declared time unit wins over the guess; only a profile's rate refutes it.
TEST_F(BadInput, ADeclaredTimeUnitIsObeyedAndAProfileRefutesItByAPowerOf1000) {
  // The base log's times in ms under a t[s] header: 0.1 Hz as declared. With the IMU500 profile
  // (600 Hz, 6000 times faster: 10^3 explains it) it is a mix-up, refused naming file and factor.
  rewrite(dir_ / "sim/base.csv", dir_ / "ms_under_s.csv", "t[s],gx,gy,gz,ax,ay,az",
          [](int i, const std::string& c) { return i == 0 ? scaled(c, 1e3) : c; });
  const std::string site[] = {"--lat", "23", "--height", "30"};
  const CliRun with_profile = inswb({"calibrate", "accel", p("ms_under_s.csv"), "--profile", profile(), site[0],
                                     site[1], site[2], site[3], "-o", p("tu_cal")});
  EXPECT_EQ(with_profile.code, kExitBadInput) << with_profile.err;
  EXPECT_THAT(with_profile.err, HasSubstr(p("ms_under_s.csv") + ": "));
  EXPECT_THAT(with_profile.err, HasSubstr("declared unit [s]"));
  EXPECT_THAT(with_profile.err, HasSubstr("6000 times faster"));
  EXPECT_THAT(with_profile.err, HasSubstr("milliseconds read as seconds"));
  EXPECT_FALSE(fs::exists(dir_ / "tu_cal/accel_calibration.json"));
  // --time-unit s declares it as the header does: the same refusal with the profile.
  const CliRun option_s =
      inswb({"allan", p("ms_as_s.csv"), "--time-unit", "s", "--profile", profile(), "-o", p("tu_allan_s")});
  EXPECT_EQ(option_s.code, kExitBadInput) << option_s.err;
  EXPECT_THAT(option_s.err, HasSubstr("6000 times faster"));
  // Without a profile nothing refutes the declared unit: a warning, printed and recorded.
  const CliRun declared = inswb({"allan", p("ms_under_s.csv"), "-o", p("tu_declared")});
  ASSERT_EQ(declared.code, kExitOk) << declared.err;
  EXPECT_THAT(declared.err, HasSubstr("warning: " + p("ms_under_s.csv") +
                                      ": time_units: the time column gives 0.1 Hz in its declared unit [s]"));
  const auto checks = read_json(dir_ / "tu_declared/noise.json")["input_checks"];
  EXPECT_EQ(checks["status"], "passed");
  ASSERT_EQ(checks["findings"].size(), 1u);
  EXPECT_EQ(checks["findings"][0]["check"], "time_units");
  EXPECT_EQ(checks["findings"][0]["verdict"], "WARN");
  // --time-unit ms reads the undeclared ms log as the 100 Hz log it is: the plain log's analysis.
  const CliRun ms = inswb({"allan", p("ms_as_s.csv"), "--time-unit", "ms", "-o", p("tu_ms")});
  ASSERT_EQ(ms.code, kExitOk) << ms.err;
  EXPECT_THAT(ms.err, Not(HasSubstr("time_units")));
  ASSERT_EQ(inswb({"allan", p("plain.csv"), "-o", p("tu_plain")}).code, kExitOk);
  const auto a = read_json(dir_ / "tu_ms/noise.json"), b = read_json(dir_ / "tu_plain/noise.json");
  EXPECT_DOUBLE_EQ(a["sample_rate_hz"].get<double>(), 100.0);
  EXPECT_EQ(a["axes"]["gyro_x"]["adev"], b["axes"]["gyro_x"]["adev"]);
  EXPECT_EQ(read_json(dir_ / "tu_ms/noise.json")["provenance"]["options"]["time_unit"], "ms");
  // The ms-as-s refusal stays for an undeclared column (the table above), and --time-unit on a
  // log with no time column is refused.
  const CliRun no_t = inswb({"inspect", p("no_time.csv"), "--rate", "100", "--time-unit", "ms"});
  EXPECT_EQ(no_t.code, kExitBadInput);
  EXPECT_THAT(no_t.err, HasSubstr("drop --time-unit"));
  const CliRun bad_word = inswb({"inspect", p("plain.csv"), "--time-unit", "min"});
  EXPECT_EQ(bad_word.code, kExitBadInput);
  EXPECT_THAT(bad_word.err, HasSubstr("--time-unit 'min' is not one of: s, ms, us, ns"));
}

// The issue's case: the demo's 12-pose accelerometer session (200 Hz) in ms under t[s], with the
// IMU500 profile (600 Hz). 0.2 Hz is 3000 times slower than the profile, which 10^3 explains: it
// is refused (it had been exit 0 with 4671 "static poses"); the same log declared t[ms] is read
// and calibrated as the 200 Hz session it is.
TEST_F(BadInput, TheDemoAccelerometerSessionInMsUnderSecondsIsRefusedWithItsProfile) {
  const CliRun sim =
      inswb({"simulate", (testsupport::source_dir() / "datasets/demo/accel_12pos.yaml").string(), "-o", p("demo12")});
  ASSERT_EQ(sim.code, kExitOk) << sim.err;
  rewrite(dir_ / "demo12/accel_12pos.csv", dir_ / "demo12_ms_s.csv", "t[s],gx,gy,gz,ax,ay,az",
          [](int i, const std::string& c) { return i == 0 ? scaled(c, 1e3) : c; });
  rewrite(dir_ / "demo12/accel_12pos.csv", dir_ / "demo12_ms.csv", "t[ms],gx,gy,gz,ax,ay,az",
          [](int i, const std::string& c) { return i == 0 ? scaled(c, 1e3) : c; });
  const std::vector<std::string> site = {"--lat", "23", "--height", "30", "--profile", profile()};
  std::vector<std::string> args = {"calibrate", "accel", p("demo12_ms_s.csv"), "-o", p("demo12_out")};
  args.insert(args.end(), site.begin(), site.end());
  const CliRun refused = inswb(args);
  EXPECT_EQ(refused.code, kExitBadInput) << refused.out;
  EXPECT_THAT(refused.err, HasSubstr(p("demo12_ms_s.csv") + ": "));
  EXPECT_THAT(refused.err, HasSubstr("0.2 Hz in its declared unit [s] (the profile says 600 Hz)"));
  EXPECT_THAT(refused.err, HasSubstr("3000 times faster"));
  EXPECT_THAT(refused.out, Not(HasSubstr("static poses")));
  args[2] = p("demo12_ms.csv");
  const CliRun ms = inswb(args);
  ASSERT_EQ(ms.code, kExitOk) << ms.err;
  EXPECT_THAT(ms.out, HasSubstr("calibrate accel: 12 static poses"));
}

// NIST's NBS14 set is 1 Hz: as a gyro channel under t[s], allan reads it and gives NIST's OADEV
// (SP 1065 p.108) in rad/s: the deg/h of the column times pi/(180 * 3600).
TEST_F(BadInput, Nbs14At1HzUnderADeclaredSecondIsAnalysed) {
  INSWB_SHARED_DATA_OR_SKIP(nbs14, "allan/nbs14_1000pt_freq.txt");
  std::ifstream in(nbs14);
  std::string line, csv = "t[s],gx[deg/h]\n";
  for (int k = 0; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') csv += std::to_string(k++) + "," + line + "\n";
  write_text(dir_ / "nbs14.csv", csv);
  const CliRun r = inswb({"allan", p("nbs14.csv"), "-o", p("nbs14_out")});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.err, HasSubstr("time_units: the time column gives 1 Hz in its declared unit [s]"));
  const auto j = read_json(dir_ / "nbs14_out/noise.json");
  EXPECT_DOUBLE_EQ(j["sample_rate_hz"].get<double>(), 1.0);
  EXPECT_EQ(j["input_checks"]["findings"][0]["verdict"], "WARN");
  const auto& axis = j["axes"]["gyro_x"];
  const std::map<double, double> nist = {{1.0, 0.2922319}, {10.0, 0.09159953}, {100.0, 0.03241343}};  // OADEV, deg/h
  int found = 0;
  for (std::size_t i = 0; i < axis["tau_s"].size(); ++i) {
    const auto it = nist.find(axis["tau_s"][i].get<double>());
    if (it == nist.end()) continue;
    ++found;
    const double expected = units::deg_h_to_rad_s(it->second);
    EXPECT_NEAR(axis["adev"][i].get<double>(), expected, 1e-6 * expected) << "tau " << it->first;
  }
  EXPECT_EQ(found, 3);
  // Undeclared, the same file is the ms-as-s mix-up.
  write_text(dir_ / "nbs14_t.csv", std::regex_replace(csv, std::regex("^t\\[s\\]"), "t"));
  const CliRun undeclared = inswb({"allan", p("nbs14_t.csv"), "-o", p("nbs14_t_out")});
  EXPECT_EQ(undeclared.code, kExitBadInput);
  EXPECT_THAT(undeclared.err, HasSubstr("milliseconds read as seconds"));
}

TEST_F(BadInput, ReportWritesBesideItsPdfAndNothingOnFailure) {
  // A results folder with one (good) noise.json, reported elsewhere: the folder is not touched.
  ASSERT_EQ(inswb({"allan", p("plain.csv"), "-o", p("rep_in")}).code, kExitOk);
  const auto before = snapshot(dir_ / "rep_in");
  fs::create_directories(dir_ / "rep_out");
  const CliRun r = inswb({"report", p("rep_in"), "-o", p("rep_out/r.pdf")});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(snapshot(dir_ / "rep_in"), before);
  EXPECT_TRUE(fs::exists(dir_ / "rep_out/r.pdf"));
  EXPECT_TRUE(fs::exists(dir_ / "rep_out/figures"));
  // A corrupted result file: exit 2, and neither a PDF nor figures appear.
  write_text(dir_ / "rep_in/noise.json", "{\"schema_version\": 1, \"axes\": 12");
  const CliRun bad = inswb({"report", p("rep_in"), "-o", p("rep_bad.pdf")});
  EXPECT_EQ(bad.code, kExitBadInput) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "rep_bad.pdf"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".figures"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace inswb::app
