// `inswb export` on the demo session's results, as a user runs it: the bar of issue 28 (every
// format writes the white-noise densities of imu.yaml), Kalibr byte for byte, the rate keys, and
// the exit codes of bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <inswb/app/exit_codes.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {
using ::testing::HasSubstr;
using testsupport::slurp;
using testsupport::temp_dir;
namespace fs = std::filesystem;

class ExportDemo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = temp_dir("export_demo");
    const CliRun demo = inswb({"demo", "-o", dir_.string(), "--no-db"});
    ASSERT_EQ(demo.code, kExitOk) << demo.err;
    imu_ = YAML::Load(slurp(dir_ / "imu.yaml"));
  }
  static fs::path run_export(const std::string& to, const std::string& inflate = "1") {
    const fs::path out = dir_ / ("export_" + to + "_" + inflate + ".yaml");
    const CliRun r = inswb({"export", dir_.string(), "--to", to, "--inflate", inflate, "-o", out.string()});
    EXPECT_EQ(r.code, kExitOk) << r.err;
    EXPECT_THAT(r.out, HasSubstr("export: wrote " + out.string()));
    return out;
  }
  static YAML::Node read_back(const fs::path& p) {
    std::string text = slurp(p);
    if (text.rfind("%YAML:1.0\n", 0) == 0) text = text.substr(10);  // OpenCV's header, not yaml-cpp's
    return YAML::Load(text);
  }
  static double imu(const char* key) { return imu_[key].as<double>(); }
  static inline fs::path dir_;
  static inline YAML::Node imu_;
};

TEST_F(ExportDemo, EveryFormatWritesTheDensitiesOfImuYaml) {
  const YAML::Node ov = read_back(run_export("openvins"))["imu0"];
  for (const char* k : {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
                        "gyroscope_random_walk", "update_rate"})
    EXPECT_EQ(ov[k].as<double>(), imu(k)) << k;
  const YAML::Node vins = read_back(run_export("vins"));
  EXPECT_EQ(vins["acc_n"].as<double>(), imu("accelerometer_noise_density"));
  EXPECT_EQ(vins["gyr_n"].as<double>(), imu("gyroscope_noise_density"));
  EXPECT_EQ(vins["acc_w"].as<double>(), imu("accelerometer_random_walk"));
  EXPECT_EQ(vins["gyr_w"].as<double>(), imu("gyroscope_random_walk"));
  EXPECT_GT(vins["g_norm"].as<double>(), 9.7);  // the demo's accelerometer calibration records its gravity
  const YAML::Node orb = read_back(run_export("orbslam3"));
  EXPECT_EQ(orb["IMU.NoiseGyro"].as<double>(), imu("gyroscope_noise_density"));
  EXPECT_EQ(orb["IMU.NoiseAcc"].as<double>(), imu("accelerometer_noise_density"));
  EXPECT_EQ(orb["IMU.GyroWalk"].as<double>(), imu("gyroscope_random_walk"));
  EXPECT_EQ(orb["IMU.AccWalk"].as<double>(), imu("accelerometer_random_walk"));
  EXPECT_EQ(orb["IMU.Frequency"].as<double>(), imu("update_rate"));
  // KF-GINS in its own units: deg/√h = rad/s/√Hz · (180/π) · 60, m/s/√h = m/s²/√Hz · 60.
  const YAML::Node kf = read_back(run_export("kfgins"));
  const double deg_rth = 180.0 / 3.14159265358979323846 * 60.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(kf["imunoise"]["arw"][i].as<double>(), imu("gyroscope_noise_density") * deg_rth,
                1e-15 * imu("gyroscope_noise_density") * deg_rth);
    EXPECT_NEAR(kf["imunoise"]["vrw"][i].as<double>(), imu("accelerometer_noise_density") * 60.0,
                1e-15 * imu("accelerometer_noise_density") * 60.0);
  }
  EXPECT_EQ(kf["imudatarate"].as<int>(), 200);
}

TEST_F(ExportDemo, KalibrIsImuYamlByteForByte) {
  // imu.yaml = allan's provenance lines + the model; the export = its own header + the same model.
  std::istringstream imu(slurp(dir_ / "imu.yaml"));
  std::string model, line;
  while (std::getline(imu, line))
    if (line.rfind("# inswb ", 0) != 0 && line.rfind("# input ", 0) != 0) model += line + "\n";
  const std::string text = slurp(run_export("kalibr"));
  ASSERT_GT(text.size(), model.size());
  EXPECT_EQ(text.substr(text.size() - model.size()), model);
  std::istringstream head(text.substr(0, text.size() - model.size()));
  while (std::getline(head, line)) EXPECT_EQ(line.rfind("# ", 0), 0u) << line;
}

TEST_F(ExportDemo, BoundedRandomWalkAndProvenanceAndInflation) {
  // The demo's random walks are below resolution: imu.yaml and every export say so beside the key.
  ASSERT_THAT(slurp(dir_ / "imu.yaml"), HasSubstr("rate random walk (upper bound"));
  const std::string vins = slurp(run_export("vins", "15"));
  for (const char* key : {"\nacc_w:", "\ngyr_w:"}) {
    const auto at = vins.find(key);
    ASSERT_NE(at, std::string::npos);
    EXPECT_THAT(vins.substr(at, vins.find('\n', at + 1) - at), HasSubstr("upper bound")) << key;
  }
  EXPECT_THAT(vins, HasSubstr("# input " + (dir_ / "noise.json").string() + " sha256 "));
  EXPECT_THAT(vins, HasSubstr("# input " + (dir_ / "accel_calibration.json").string() + " sha256 "));
  EXPECT_THAT(vins, HasSubstr("# input " + (dir_ / "gyro_calibration.json").string() + " sha256 "));
  EXPECT_THAT(vins, HasSubstr("--inflate 15.0: the noise figures below are 15.0 x the measured ones"));
  const YAML::Node v = read_back(dir_ / "export_vins_15.yaml");
  EXPECT_NEAR(v["gyr_n"].as<double>(), 15.0 * imu("gyroscope_noise_density"), 1e-15 * v["gyr_n"].as<double>());
  EXPECT_NEAR(v["acc_w"].as<double>(), 15.0 * imu("accelerometer_random_walk"), 1e-15 * v["acc_w"].as<double>());
}

TEST_F(ExportDemo, BadInputIsExitTwoWithTheFileAndTheReason) {
  const fs::path out = temp_dir("export_bad") / "x.yaml";
  CliRun r = inswb({"export", temp_dir("export_nothing").string(), "--to", "vins", "-o", out.string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("noise.json: not found"));
  r = inswb({"export", dir_.string(), "--to", "rovio", "-o", out.string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("one of openvins, vins, orbslam3, kfgins, kalibr"));
  for (const char* k : {"0.5", "nan", "inf", "ten"}) {
    r = inswb({"export", dir_.string(), "--to", "vins", "--inflate", k, "-o", out.string()});
    EXPECT_EQ(r.code, kExitBadInput) << k;
    EXPECT_THAT(r.err, HasSubstr("inflate")) << k;
  }
  r = inswb({"export", dir_.string(), "--to", "vins", "-o", (dir_ / "no/such/x.yaml").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("cannot create the output file"));
  const fs::path broken = temp_dir("export_broken");
  testsupport::write_text(broken / "noise.json", "{\"schema_version\": 1, \"sample_rate_hz\": 200}");
  r = inswb({"export", broken.string(), "--to", "kalibr", "-o", out.string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("key 'axes' is missing"));
  EXPECT_FALSE(fs::exists(out));
  r = inswb({"export", dir_.string(), "--to", "vins"});  // no -o: usage
  EXPECT_EQ(r.code, kExitUsage);
}

}  // namespace
}  // namespace inswb::app
