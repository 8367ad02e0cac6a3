// The inswb command line end to end: exit codes, messages, files written or not written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <inswb/app/cli.hpp>
#include <inswb/app/config_yaml.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/units.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using ::testing::HasSubstr;
using testsupport::source_dir;
using testsupport::write_text;

std::string profile(const char* name) { return (source_dir() / "devices/profiles" / name).string(); }

class Cli : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = testsupport::temp_dir("cli");
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(Cli, VersionHelpAndUsageErrors) {
  CliRun r = inswb({"--version"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_THAT(r.out, HasSubstr("inswb 0.1.0"));
  EXPECT_EQ(inswb({"--help"}).code, kExitOk);
  EXPECT_EQ(inswb({}).code, kExitUsage);
  EXPECT_EQ(inswb({"frobnicate"}).code, kExitUsage);
  r = inswb({"inspect"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_THAT(r.err, HasSubstr("LOG is required"));
  EXPECT_EQ(inswb({"simulate", "x.yaml"}).code, kExitUsage);  // -o is required
  EXPECT_EQ(inswb({"inspect", "x.csv", "--rate", "fast"}).code, kExitUsage);
}

TEST_F(Cli, EveryBundledScenarioSimulatesAndInspectsClean) {
  for (const char* scenario : {"datasets/demo/imu500_static.yaml", "datasets/scenarios/imu500_accel_12pos.yaml",
                               "datasets/scenarios/evo20m_gyro_run_z.yaml", "datasets/scenarios/evo20m_gyro_run_x.yaml",
                               "datasets/scenarios/vehicle_engine_on.yaml"}) {
    const std::string out = path(std::filesystem::path(scenario).stem().string());
    CliRun r = inswb({"simulate", (source_dir() / scenario).string(), "-o", out});
    ASSERT_EQ(r.code, kExitOk) << scenario << ": " << r.err;
    const auto truth = read_json(std::filesystem::path(out) / "truth.json");
    EXPECT_EQ(truth["schema_version"], 1);
    EXPECT_EQ(truth["provenance"]["inputs"][0]["sha256"].get<std::string>().size(), 64u);
    const std::string log = (std::filesystem::path(out) / truth["output"]["file"].get<std::string>()).string();
    r = inswb({"inspect", log, "--profile", profile("imu500.yaml"), "--lat", "23.0293", "--height", "30", "--json",
               "-o", out});
    EXPECT_EQ(r.code, kExitOk) << scenario << ":\n" << r.out;
    const auto report = nlohmann::json::parse(r.out);
    EXPECT_NEAR(report["rate_hz"].get<double>(), truth["rate_hz"].get<double>(), 1e-9);
    EXPECT_NEAR(report["duration_s"].get<double>(), truth["duration_s"].get<double>(), 1e-9);
    EXPECT_EQ(report["n_samples"], truth["n_samples"]);
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "inspect.json"));
  }
}

TEST_F(Cli, SimulationTruthMatchesTheScenario) {
  const std::string out = path("static");
  ASSERT_EQ(inswb({"simulate", (source_dir() / "datasets/demo/imu500_static.yaml").string(), "-o", out}).code, kExitOk);
  const auto t = read_json(std::filesystem::path(out) / "truth.json");
  EXPECT_EQ(t["n_samples"], 360000);
  EXPECT_NEAR(t["errors"]["gyro"]["bias"][0].get<double>(), units::deg_h_to_rad_s(0.8), 1e-18);
  EXPECT_NEAR(t["errors"]["accel"]["scale_factor"][0].get<double>(), 200e-6, 1e-18);
  // The scenario's own noise over the profile's: the demo unit is quieter than its sheet (0.007).
  EXPECT_NEAR(t["noise"]["gyro"]["white"].get<double>(), units::deg_rth_to_rad_s_rthz(0.005), 1e-18);
  EXPECT_NEAR(t["noise"]["accel"]["white"].get<double>(), 0.02 / 60.0, 1e-18);  // VRW 0.02 m/s/√h
  EXPECT_NEAR(t["segments"][0]["attitude_begin"]["yaw_deg"].get<double>(), 75.0, 1e-9);
  // Same seed, same bytes.
  const std::string again = path("static2");
  ASSERT_EQ(inswb({"simulate", (source_dir() / "datasets/demo/imu500_static.yaml").string(), "-o", again}).code,
            kExitOk);
  std::ifstream a(std::filesystem::path(out) / "imu500_static.csv"),
      b(std::filesystem::path(again) / "imu500_static.csv");
  EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(a), {}, std::istreambuf_iterator<char>(b)));
}

TEST_F(Cli, BadScenariosNameFileLineAndReasonAndWriteNothing) {
  const std::string base =
      "schema_version: 1\nrate_hz: 100\nsite: {lat_deg: 10}\nmotion: {kind: static, duration_s: 1}\n";
  struct Case {
    std::string yaml, expect;
  } cases[] = {
      {base + "colour: blue\n", "bad.yaml:5:1: unknown key 'colour'; valid keys here: schema_version"},
      {"schema_version: 1\nrate_hz: 100\nsite: {lat_deg: 100}\nmotion: {kind: static, duration_s: 1}\n",
       "latitude must lie in [-90, 90]"},
      {"schema_version: 1\nrate_hz: 100\nsite: {lat_deg: 10}\nmotion: {kind: spiral, duration_s: 1}\n",
       "bad.yaml:4:16: 'motion.kind' must be one of"},
      {"schema_version: 1\nrate_hz: fast\nsite: {lat_deg: 10}\nmotion: {kind: static, duration_s: 1}\n",
       "bad.yaml:2:10: 'rate_hz' must be a number"},
      {base + "noise: {gyro: {arw_deg_rth: -1}}\n", "must not be negative"},
      {base + "errors: {gyro: {bias_deg_h: [1, 2]}}\n", "must have 3 numbers"},
      {base + "errors: {accel: {misalignment_arcsec: [[1,0,0],[0,0,0],[0,0,0]]}}\n", "zero diagonal"},
      {base + "output: {format: xls}\n", "--format 'xls' is not one of"},
      {base + "output: {gyro: counts}\n", "counts output needs a gyro sensitivity"},
      {"schema_version: 1\nrate_hz: 100\nsite: {lat_deg: 10}\nmotion: {kind: table, segments: [{rate_deg_s: 4000, "
       "hold_s: 1}]}\n",
       "3000 deg/s"},
      {base + "profile: nowhere.yaml\n", "nowhere.yaml: no such file"},
      {"schema_version: 1\nrate_hz: [100\n", "YAML syntax"},
  };
  for (const auto& c : cases) {
    write_text(dir_ / "bad.yaml", c.yaml);
    const CliRun r = inswb({"simulate", path("bad.yaml"), "-o", path("out")});
    EXPECT_EQ(r.code, kExitBadInput) << c.yaml;
    EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.yaml;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "truth.json"));
  }
}

TEST_F(Cli, BadProfilesAreRejected) {
  write_text(dir_ / "p.yaml", "schema_version: 1\ngrade: excellent\n");
  EXPECT_THAT(inswb({"inspect", "x.csv", "--profile", path("p.yaml")}).err, HasSubstr("'grade' must be one of"));
  write_text(dir_ / "p.yaml", "schema_version: 1\naxes: [x, x, z]\n");
  EXPECT_THAT(inswb({"inspect", "x.csv", "--profile", path("p.yaml")}).err, HasSubstr("proper signed permutation"));
  write_text(dir_ / "p.yaml", "schema_version: 1\ngyro: {output: counts}\n");
  EXPECT_THAT(inswb({"inspect", "x.csv", "--profile", path("p.yaml")}).err, HasSubstr("needs sensitivity_counts_per"));
  write_text(dir_ / "p.yaml", "schema_version: 1\ngyro: {arw: 0.1}\n");
  const CliRun r = inswb({"inspect", "x.csv", "--profile", path("p.yaml")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("p.yaml:2:8: unknown key 'gyro.arw'"));
  // Found by fuzzing (tests/fuzz/corpus/profile/crash_axes_not_scalar): an axis that is a mapping,
  // not a word, escaped as a yaml-cpp exception (exit 5); now exit 2 at its line.
  write_text(dir_ / "p.yaml", "schema_version: 1\naxes: [x, y, {z: 1}]\n");
  const CliRun nested = inswb({"inspect", "x.csv", "--profile", path("p.yaml")});
  EXPECT_EQ(nested.code, kExitBadInput) << nested.err;
  EXPECT_THAT(nested.err, HasSubstr("p.yaml:2"));
}

TEST_F(Cli, ShippedProfilesAllLoad) {
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "devices/profiles")) {
    const DeviceProfile p = load_profile(e.path());
    EXPECT_FALSE(p.name.empty()) << e.path();
    EXPECT_TRUE(p.grade.has_value()) << e.path();
  }
  const DeviceProfile imu500 = load_profile(profile("imu500.yaml"));  // paper Table 1
  EXPECT_DOUBLE_EQ(imu500.rate_hz, 600.0);
  EXPECT_NEAR(imu500.spec.gyro_bias_instability, 0.3 * units::kDegToRad / 3600.0,
              1e-15 * std::abs(0.3 * units::kDegToRad / 3600.0));
  EXPECT_NEAR(imu500.spec.gyro_arw, 0.007 * units::kDegToRad / 60.0, 1e-15 * std::abs(0.007 * units::kDegToRad / 60.0));
  EXPECT_NEAR(imu500.spec.accel_vrw, 0.0288 / 60.0, 1e-15 * std::abs(0.0288 / 60.0));
  EXPECT_NEAR(imu500.spec.accel_bias_instability, 20e-6 * 9.80665, 1e-15 * std::abs(20e-6 * 9.80665));
  const DeviceProfile rqh = load_profile(profile("imar_inav_rqh_10018.yaml"));  // paper Table 5
  EXPECT_NEAR(rqh.spec.accel_vrw, 8e-6 * 9.80665, 1e-15 * std::abs(8e-6 * 9.80665));
  EXPECT_NEAR(rqh.spec.gyro_arw, 0.0015 * units::kDegToRad / 60.0, 1e-15 * std::abs(0.0015 * units::kDegToRad / 60.0));
  const DeviceProfile laser = load_profile(profile("psins_lasergyro.yaml"));
  EXPECT_EQ(laser.C_s_b * Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(2, 1, -3));  // RFU -> FRD
}

TEST_F(Cli, InspectExitCodesForBadLogs) {
  write_text(dir_ / "nan.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n0.01,nan,0,0,0,0,-9.8\n0.02,0,0,0,0,0,-9.8\n");
  CliRun r = inswb({"inspect", path("nan.csv")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.out, HasSubstr("FAIL  non_finite: 1 NaN or infinite values (first at line 3)"));
  write_text(dir_ / "trunc.csv", "t,gx,gy,gz\n0,0,0,0\n0.01,0,0\n");
  r = inswb({"inspect", path("trunc.csv")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("trunc.csv:3: expected 4 fields as in the header, found 3 (truncated line?)"));
  r = inswb({"inspect", path("missing.csv")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("missing.csv: cannot open"));
  write_text(dir_ / "one.csv", "t,gx\n0,1\n");
  EXPECT_THAT(inswb({"inspect", path("one.csv")}).err, HasSubstr("a single sample"));
  EXPECT_THAT(inswb({"inspect", path("one.csv"), "--lat", "91"}).err, HasSubstr("latitude must lie in"));
  EXPECT_THAT(inswb({"inspect", path("one.csv"), "--gyro-unit", "rpm"}).err,
              HasSubstr("gyro unit 'rpm' is not one of"));
}

// The verdicts on every real IMU log in shared/data: right rate, duration and units when read
// as documented; a named unit mix-up when read wrongly.
struct RealLog {
  const char* file;
  std::vector<std::string> options;
  double rate_hz, duration_s;
};

TEST(RealDataCli, InspectGivesTheRightRateDurationAndUnitVerdict) {
  INSWB_SHARED_DATA_OR_SKIP(base, "align/psins_lasergyro.imu");
  const auto d = testsupport::shared_data_dir();
  const std::string imucal_map = "ax=acc_x,ay=acc_y,az=acc_z,gx=gyr_x,gy=gyr_y,gz=gyr_z";
  const std::vector<RealLog> logs = {
      {"align/psins_lasergyro.imu", {"--profile", profile("psins_lasergyro.yaml")}, 100.0, 1847.18},
      {"calib/imu_tk_xsens/xsens_acc.mat",
       {"--columns", "t,ax,ay,az", "--profile", profile("xsens_mti_imutk.yaml")},
       100.0,
       0.0},
      {"calib/imu_tk_xsens/xsens_gyro.mat",
       {"--columns", "t,gx,gy,gz", "--profile", profile("xsens_mti_imutk.yaml")},
       100.0,
       0.0},
      {"calib/imucal/annotated_session.csv",
       {"--columns", imucal_map, "--rate", "204.8", "--profile", profile("imucal_mems.yaml")},
       204.8,
       9414 / 204.8},
      {"calib/imucal/example_ferraris_session.csv",
       {"--columns", imucal_map, "--rate", "102.4", "--gyro-unit", "deg/s"},
       102.4,
       10376 / 102.4},
      {"calib/mikoff_mpu9150/imu0.log",
       {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100", "--profile", profile("mpu9150_mikoff.yaml")},
       100.0,
       159.69},
      {"calib/mikoff_mpu9150/imu1.log", {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100"}, 100.0, 0.0},
      {"calib/mikoff_mpu9150/imu2.log", {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100"}, 100.0, 0.0},
      {"calib/mikoff_mpu9150/imu3.log", {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100"}, 100.0, 0.0},
      {"calib/mikoff_mpu9150/imu4.log", {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100"}, 100.0, 0.0},
  };
  for (const auto& l : logs) {
    std::vector<std::string> args = {"inspect", (d / l.file).string(), "--json"};
    args.insert(args.end(), l.options.begin(), l.options.end());
    const CliRun r = inswb(args);
    EXPECT_EQ(r.code, kExitOk) << l.file << "\n" << r.out << r.err;
    if (r.code != kExitOk) continue;
    const auto j = nlohmann::json::parse(r.out);
    // The Xsens timestamps jitter (9.0–10.4 ms): its rate is right to 1 %.
    EXPECT_NEAR(j["rate_hz"].get<double>(), l.rate_hz, 0.01 * l.rate_hz) << l.file;
    if (l.duration_s > 0) {
      EXPECT_NEAR(j["duration_s"].get<double>(), l.duration_s, 1e-6) << l.file;
    }
    for (const auto& f : j["findings"]) {
      const std::string check = f["check"];
      if (check == "accel_units" || check == "gyro_units") {
        EXPECT_NE(f["verdict"], "FAIL") << l.file << ": " << f["message"];
      }
    }
  }
  // Read wrongly, the mix-up is named.
  struct Wrong {
    const char* file;
    std::vector<std::string> options;
    const char* expect;
  };
  const std::vector<Wrong> wrong = {
      {"calib/imucal/example_ferraris_session.csv",
       {"--columns", imucal_map, "--rate", "102.4"},
       "deg/s read as rad/s"},
      {"calib/imucal/annotated_session.csv", {"--columns", imucal_map, "--rate", "204.8"}, "raw counts read as SI"},
      {"calib/imu_tk_xsens/xsens_acc.mat", {"--columns", "t,ax,ay,az"}, "raw counts read as SI"},
      {"calib/mikoff_mpu9150/imu0.log",
       {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100", "--accel-unit", "g"},
       "m/s^2 read as g"},
      {"calib/mikoff_mpu9150/imu0.log",
       {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100", "--accel-unit", "m/s"},
       "rates read as increments"},
      {"align/psins_lasergyro.imu", {"--profile", profile("imu500.yaml")}, "profile_rate"},
  };
  for (const auto& w : wrong) {
    std::vector<std::string> args = {"inspect", (d / w.file).string()};
    args.insert(args.end(), w.options.begin(), w.options.end());
    const CliRun r = inswb(args);
    EXPECT_THAT(r.out, HasSubstr(w.expect)) << w.file << "\n" << r.out << r.err;
  }
}

}  // namespace
}  // namespace inswb::app
