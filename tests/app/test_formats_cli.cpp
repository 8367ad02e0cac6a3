// The field's formats end to end: inspect, allan, calibrate and align give the same results on a
// NovAtel log (binary and ASCII) and on a ROS bag as on the CSV of the same samples; the site
// comes from the receiver's BESTPOS or a GGA file and is checked against --lat.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/log_io.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using ::testing::HasSubstr;
using testsupport::write_text;
namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A scenario of the repository with its output replaced.
void scenario_as(const fs::path& from, const fs::path& to, const std::string& output) {
  std::string text = read_file(from);
  text = std::regex_replace(text, std::regex("\noutput: .*\n"), "\noutput: " + output + "\n");
  text = std::regex_replace(text, std::regex("profile: \\.\\./\\.\\./"),
                            "profile: " + testsupport::source_dir().string() + "/");
  write_text(to, text);
}

// A result without what names its input (paths, hashes, format, the log's own time base).
nlohmann::json results_of(const fs::path& file) {
  nlohmann::json j = read_json(file);
  // The lag of a ROS 2 bag's stamps behind its log times is the container's, like its time base.
  for (const char* k : {"provenance", "source", "format", "device", "time_base", "stamp_lag_s"}) j.erase(k);
  return j;
}

class FormatsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("formats_cli");
    const fs::path demo = testsupport::source_dir() / "datasets/demo/imu500_static.yaml";
    const fs::path accel = testsupport::source_dir() / "datasets/scenarios/imu500_accel_12pos.yaml";
    // Static: 10 min at 600 Hz cut to 100 Hz to keep the test short.
    for (const auto& [name, output] : std::vector<std::pair<std::string, std::string>>{
             {"static_nov", "{format: novatel, imu_type: hg1700-ag58, file: static.gps}"},
             {"static_asc", "{format: novatel, imu_type: hg1700-ag58, encoding: ascii, file: static.asc}"},
             {"static_csv", "{format: csv, file: static.csv}"},
             {"accel_nov", "{format: novatel, imu_type: isa100c, file: accel.gps}"},
             {"accel_csv", "{format: csv, file: accel.csv}"}}) {
      const bool is_accel = name.rfind("accel", 0) == 0;
      scenario_as(is_accel ? accel : demo, dir_ / (name + ".yaml"), output);
      std::string text = read_file(dir_ / (name + ".yaml"));
      text = std::regex_replace(text, std::regex("duration_s: 600"), "duration_s: 400");
      text = std::regex_replace(text, std::regex("\nseed:"), "\nrate_hz: 100\nseed:");
      write_text(dir_ / (name + ".yaml"), text);
      const CliRun r = inswb({"simulate", (dir_ / (name + ".yaml")).string(), "-o", (dir_ / name).string()});
      ASSERT_EQ(r.code, kExitOk) << r.err;
    }
    // The CSV of the very samples of each NovAtel log (increments, GPS time).
    for (const char* f : {"static_nov/static.gps", "static_asc/static.asc", "accel_nov/accel.gps"}) {
      const fs::path p = dir_ / f;
      write_imu_log(read_imu_log(p, {}), fs::path(p).replace_extension(".samples.csv"), LogFormat::kCsv);
    }
    // A ROS user's profile: no `axes`, so that the bag's REP-103 axes are mapped to FRD.
    write_text(dir_ / "imu500_ros.yaml",
               std::regex_replace(read_file(testsupport::source_dir() / "devices/profiles/imu500.yaml"),
                                  std::regex("\naxes:[^\n]*"), ""));
    const std::string script = (testsupport::source_dir() / "tests/support/csv_to_rosbag.py").string();
    for (const auto& [csv, bag] : {std::pair<const char*, const char*>{"static_csv/static.csv", "static.bag"},
                                   {"accel_csv/accel.csv", "accel.bag"}}) {
      const std::string cmd = "/usr/bin/python3 " + script + " " + (dir_ / csv).string() + " " + (dir_ / bag).string() +
                              " --compression lz4";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    // The same CSVs as rosbag2 bag folders, written by the tests' own Python writer (no inswb code).
    const std::string ros2 = (testsupport::source_dir() / "tests/support/csv_to_rosbag2.py").string();
    for (const auto& [csv, bag] : {std::pair<const char*, const char*>{"static_csv/static.csv", "static_bag2"},
                                   {"accel_csv/accel.csv", "accel_bag2"}}) {
      const std::string cmd = "/usr/bin/python3 " + ros2 + " " + (dir_ / csv).string() + " " + (dir_ / bag).string() +
                              " --folder --layout iron";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // Runs `args` on each log, into its own folder, and expects equal `result` files.
  static void expect_same(const std::vector<std::string>& args, const std::string& result, const fs::path& a,
                          const fs::path& b, const std::vector<std::string>& extra = {}) {
    nlohmann::json first;
    for (const fs::path& log : {a, b}) {
      const fs::path out = dir_ / ("out_" + args[0] + "_" + log.filename().string());
      std::vector<std::string> cmd = args;
      cmd.push_back(log.string());
      cmd.insert(cmd.end(), extra.begin(), extra.end());
      cmd.insert(cmd.end(), {"-o", out.string()});
      const CliRun r = inswb(cmd);
      ASSERT_EQ(r.code, kExitOk) << log << "\n" << r.err;
      const nlohmann::json j = results_of(out / result);
      if (log == a) {
        first = j;
      } else {
        EXPECT_EQ(j, first) << args[0] << " on " << b << " differs from " << a << ":\n"
                            << nlohmann::json::diff(first, j).dump(1);
      }
    }
  }
  static fs::path dir_;
};
fs::path FormatsCli::dir_;

const std::string kProfile() { return (testsupport::source_dir() / "devices/profiles/imu500.yaml").string(); }

TEST_F(FormatsCli, NovatelBinaryAndAsciiGiveTheCsvResults) {
  for (const char* f : {"static_nov/static.gps", "static_asc/static.asc"}) {
    const fs::path log = dir_ / f, csv = fs::path(log).replace_extension(".samples.csv");
    const std::vector<std::string> site = {"--site-from", log.string()};
    expect_same({"inspect"}, "inspect.json", log, csv, site);
    expect_same({"allan"}, "noise.json", log, csv, {"--profile", kProfile()});
    expect_same({"align"}, "alignment.json", log, csv, {"--site-from", log.string(), "--profile", kProfile()});
  }
  const fs::path accel = dir_ / "accel_nov/accel.gps";
  expect_same({"calibrate", "accel"}, "accel_calibration.json", accel,
              fs::path(accel).replace_extension(".samples.csv"), {"--site-from", accel.string()});
}

TEST_F(FormatsCli, RosBagGivesTheCsvResults) {
  const std::vector<std::string> site = {"--lat", "23.0293", "--lon", "120.2203", "--height", "30"};
  const fs::path csv = dir_ / "static_csv/static.csv", bag = dir_ / "static.bag";
  expect_same({"inspect"}, "inspect.json", csv, bag, site);
  const std::string profile = (dir_ / "imu500_ros.yaml").string();
  expect_same({"allan"}, "noise.json", csv, bag, {"--profile", profile});
  std::vector<std::string> align_args = site;
  align_args.insert(align_args.end(), {"--profile", profile});
  expect_same({"align"}, "alignment.json", csv, bag, align_args);
  expect_same({"calibrate", "accel"}, "accel_calibration.json", dir_ / "accel_csv/accel.csv", dir_ / "accel.bag", site);
  // A profile that declares its axes overrides REP-103: the bag is then read as given, and the
  // alignment sees the unit upside down (roll near 180°), as that profile says.
  const CliRun r =
      inswb({"align", bag.string(), "--lat", "23.0293", "--profile", kProfile(), "-o", (dir_ / "flu").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_GT(std::abs(read_json(dir_ / "flu/alignment.json")["roll_deg"].get<double>()), 170.0);
}

// issue 26's bar: a rosbag2 bag folder and its .db3 give the CSV's results, exactly.
TEST_F(FormatsCli, Rosbag2FolderAndItsDb3GiveTheCsvResults) {
  const std::vector<std::string> site = {"--lat", "23.0293", "--lon", "120.2203", "--height", "30"};
  const std::string profile = (dir_ / "imu500_ros.yaml").string();
  std::vector<std::string> align_args = site;
  align_args.insert(align_args.end(), {"--profile", profile});
  const fs::path csv = dir_ / "static_csv/static.csv";
  fs::path db3;
  for (const auto& e : fs::directory_iterator(dir_ / "static_bag2"))
    if (e.path().extension() == ".db3") db3 = e.path();
  ASSERT_FALSE(db3.empty());
  for (const fs::path& bag : {dir_ / "static_bag2", db3}) {
    expect_same({"inspect"}, "inspect.json", csv, bag, site);
    expect_same({"allan"}, "noise.json", csv, bag, {"--profile", profile});
    expect_same({"align"}, "alignment.json", csv, bag, align_args);
  }
  expect_same({"calibrate", "accel"}, "accel_calibration.json", dir_ / "accel_csv/accel.csv", dir_ / "accel_bag2",
              site);
  // Results inside the bag folder would change the bag they came from.
  const CliRun r = inswb({"inspect", (dir_ / "static_bag2").string(), "-o", (dir_ / "static_bag2/out").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("inside the input bag folder"));
}

// The MCAP files Foxglove's writer made of the fixtures' CSVs (tests/fixtures/ros2) give the
// CSV's results, chunks uncompressed, lz4 or zstd.
TEST_F(FormatsCli, McapOfEveryCompressionGivesTheCsvResults) {
  const fs::path fixtures = testsupport::source_dir() / "tests/fixtures/ros2";
  const std::vector<std::string> site = {"--lat", "23.0293", "--lon", "120.2203", "--height", "30"};
  const std::string profile = (fixtures / "imu500_ros.yaml").string();
  std::vector<std::string> align_args = site;
  align_args.insert(align_args.end(), {"--profile", profile});
  for (const char* compression : {"none", "lz4", "zstd"}) {
    const fs::path mcap = fixtures / (std::string("static_") + compression + ".mcap");
    expect_same({"inspect"}, "inspect.json", fixtures / "static.csv", mcap, site);
    expect_same({"allan"}, "noise.json", fixtures / "static.csv", mcap, {"--profile", profile});
    expect_same({"align"}, "alignment.json", fixtures / "static.csv", mcap, align_args);
    expect_same({"calibrate", "accel"}, "accel_calibration.json", fixtures / "accel.csv",
                fixtures / (std::string("accel_") + compression + ".mcap"), site);
  }
  // The bar, in its own words: the attitude of `align` to 1e-6 degree.
  const nlohmann::json a = read_json(dir_ / "out_align_static.csv/alignment.json");
  const nlohmann::json b = read_json(dir_ / "out_align_static_zstd.mcap/alignment.json");
  for (const char* k : {"roll_deg", "pitch_deg", "yaw_deg"})
    EXPECT_NEAR(a[k].get<double>(), b[k].get<double>(), 1e-6) << k;
}

// A session whose logs are ROS 2 bags: a bag folder (hashed as its files) with its topic named
// in `input:`, and an MCAP; run twice, the second run reuses both stages; a changed file of the
// bag makes its stage run again (and align, which takes the allan stage's noise.json).
TEST_F(FormatsCli, SessionOfRos2BagsIsIncremental) {
  const fs::path fixtures = testsupport::source_dir() / "tests/fixtures/ros2";
  const fs::path bag = dir_ / "session_bag2";
  fs::copy(dir_ / "static_bag2", bag, fs::copy_options::recursive | fs::copy_options::skip_existing);
  write_text(dir_ / "ros2_session.yaml",
             "schema_version: 1\nunit: {serial: ROS2-001, profile: " + (dir_ / "imu500_ros.yaml").string() +
                 "}\nsite: {lat_deg: 23.0293, lon_deg: 120.2203, height_m: 30}\nstages:\n  allan:\n    log: " +
                 bag.string() + "\n    input: {format: rosbag2, topic: /imu}\n  align:\n    log: " +
                 (fixtures / "static_zstd.mcap").string() + "\n  report: {enabled: false}\n");
  const fs::path out = dir_ / "ros2_session_out";
  const std::vector<std::string> run = {"run",  (dir_ / "ros2_session.yaml").string(), "-o", out.string(),
                                        "--db", (dir_ / "ros2_history.db").string()};
  CliRun r = inswb(run);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(fs::exists(out / "noise.json"));
  EXPECT_TRUE(fs::exists(out / "alignment.json"));
  r = inswb(run);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("allan: unchanged since"));
  EXPECT_THAT(r.out, HasSubstr("align: unchanged since"));
  std::ofstream(bag / "metadata.yaml", std::ios::app) << "# touched\n";
  r = inswb(run);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("allan: running"));
  EXPECT_THAT(r.out, HasSubstr("align: running"));  // it takes the new noise.json
}

TEST_F(FormatsCli, ProvenanceKeepsGpsTimeAndTheSiteSource) {
  const fs::path log = dir_ / "static_nov/static.gps";
  const CliRun r = inswb({"inspect", log.string(), "--site-from", log.string(), "-o", (dir_ / "prov").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const nlohmann::json p = read_json(dir_ / "prov/inspect.json")["provenance"];
  EXPECT_EQ(p["log"]["time_base"], "gps");
  EXPECT_EQ(p["log"]["first_gps"]["week"], 2300);
  EXPECT_THAT(p["log"]["device"].get<std::string>(), HasSubstr("hg1700-ag58"));
  EXPECT_EQ(p["options"]["site_from_fix"]["records"], "BESTPOS");
  EXPECT_NEAR(p["options"]["site_from_fix"]["lat_deg"].get<double>(), 23.0293, 1e-9);
  ASSERT_EQ(p["inputs"].size(), 2u);  // the log, and the site file (the same file, hashed as an input)
}

TEST_F(FormatsCli, SiteFromAndLatMustAgreeWithinAMetre) {
  const fs::path log = dir_ / "static_nov/static.gps";
  // 23.0293° ± 5e-6° is 0.55 m of latitude: accepted; 2e-5° (2.2 m) is refused with exit 2.
  CliRun r = inswb({"inspect", log.string(), "--site-from", log.string(), "--lat", "23.029305"});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  r = inswb({"inspect", log.string(), "--site-from", log.string(), "--lat", "23.02932"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("--lat differs by 2.2"));
  r = inswb({"inspect", log.string(), "--site-from", log.string(), "--lat", "23.0293", "--height", "32"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("--height differs by 2.00 m"));
  // A CSV has no receiver records: --site-from it names the file and the reason.
  r = inswb(
      {"inspect", (dir_ / "static_csv/static.csv").string(), "--site-from", (dir_ / "static_csv/static.csv").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err,
              HasSubstr("static.csv: no NovAtel or NMEA record at all"));  // its bytes are skipped as a capture's are
}

// Issue 24: a receiver's terminal capture (replies, prompts) is read, the skipped bytes reported;
// a GGA without geoid separation advises what the command line accepts, and that advice works.
TEST_F(FormatsCli, ATerminalCaptureIsReadAndItsSkippedBytesReported) {
  const std::string clean = read_file(dir_ / "static_asc/static.asc");
  write_text(dir_ / "capture.txt", "<OK\r\n[COM1]" + clean + "<OK\r\n[COM1]");
  const CliRun r = inswb({"inspect", (dir_ / "capture.txt").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(novatel)"));
  EXPECT_THAT(r.out, HasSubstr("note       22 bytes between records skipped, the first at byte 0"));
  const CliRun j = inswb({"inspect", (dir_ / "capture.txt").string(), "--json"});
  ASSERT_EQ(j.code, kExitOk) << j.err;
  const auto report = nlohmann::json::parse(j.out);
  EXPECT_THAT(report["reader_notes"][0].get<std::string>(), HasSubstr("22 bytes between records skipped"));
  const auto plain = nlohmann::json::parse(inswb({"inspect", (dir_ / "static_asc/static.asc").string(), "--json"}).out);
  EXPECT_EQ(report["n_samples"], plain["n_samples"]);
  EXPECT_EQ(report["channels"], plain["channels"]);
  // Only replies and prompts: no record, exit 2 naming the file.
  write_text(dir_ / "replies.txt", "<OK\r\n[COM1]<OK\r\n[COM1]");
  const CliRun none = inswb({"inspect", (dir_ / "replies.txt").string(), "--format", "novatel"});
  EXPECT_EQ(none.code, kExitBadInput);
  EXPECT_THAT(none.err, HasSubstr("replies.txt: no NovAtel record at all"));
}

TEST_F(FormatsCli, AGgaWithoutGeoidSeparationAdvisesASiteThatWorks) {
  std::string fields = "GNGGA,120010.00,4724.0000,N,00830.6000,E,1,12,0.8,392.1,M,,M,,";
  std::uint8_t x = 0;
  for (const char c : fields) x ^= static_cast<std::uint8_t>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", x);
  write_text(dir_ / "nosep.nmea", "$" + fields + tail);
  const std::string log = (dir_ / "static_csv/static.csv").string();
  const CliRun r = inswb({"inspect", log, "--site-from", (dir_ / "nosep.nmea").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("nosep.nmea:1:"));
  EXPECT_THAT(r.err, HasSubstr("--lat 47.40000000 --lon 8.51000000 --height H instead of --site-from"));
  EXPECT_THAT(r.err, HasSubstr("392.100 m"));
  // The advice: the site on the command line works; --height alone (the old advice) does not.
  EXPECT_EQ(inswb({"inspect", log, "--lat", "47.4", "--lon", "8.51", "--height", "440.4"}).code, kExitOk);
  const CliRun height = inswb({"inspect", log, "--site-from", (dir_ / "nosep.nmea").string(), "--height", "440.4"});
  EXPECT_EQ(height.code, kExitBadInput);
  const CliRun alone = inswb({"inspect", log, "--height", "440.4"});
  EXPECT_EQ(alone.code, kExitBadInput);
  EXPECT_THAT(alone.err, HasSubstr("need --lat"));
}

TEST_F(FormatsCli, StartGpsNeedsGpsTime) {
  const CliRun r = inswb({"inspect", (dir_ / "static_csv/static.csv").string(), "--start-gps", "100"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("need a log with GPS time"));
  const CliRun ok =
      inswb({"inspect", (dir_ / "static_nov/static.gps").string(), "--start-gps", "3700", "--end-gps", "3760"});
  ASSERT_EQ(ok.code, kExitOk) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("over 60"));
  // Options of one format on another are mix-ups, refused rather than ignored.
  const CliRun topic = inswb({"inspect", (dir_ / "static_csv/static.csv").string(), "--topic", "/imu"});
  EXPECT_EQ(topic.code, kExitBadInput);
  EXPECT_THAT(topic.err, HasSubstr("--topic is for ROS bags"));
  const CliRun type =
      inswb({"allan", (dir_ / "static.bag").string(), "--imu-type", "stim300", "-o", (dir_ / "x").string()});
  EXPECT_EQ(type.code, kExitBadInput);
  EXPECT_THAT(type.err, HasSubstr("--imu-type is for NovAtel logs"));
}

}  // namespace
}  // namespace inswb::app
