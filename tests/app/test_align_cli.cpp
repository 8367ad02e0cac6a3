// `inswb align` end to end: the three files DESIGN specifies, the attitude against the simulated
// truth within the textbook limits, the evaluation tables, exit 3 where heading is unobservable,
// bad input writing nothing, and the real disturbed-base log giving a stable heading.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/units.hpp>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using ::testing::HasSubstr;
using testsupport::write_text;

std::string imu500() { return (testsupport::source_dir() / "devices/profiles/imu500.yaml").string(); }

class AlignCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("align_cli");
    // 5 minutes of the paper's IMU500 (Table 1 noise) at 200 Hz, 30 S, yaw near ±180°, tilted, with
    // turn-on biases inside the spec sheet and outliers.
    write_text(dir_ / "s.yaml",
               "schema_version: 1\nseed: 11\nrate_hz: 200\nprofile: " + imu500() +
                   "\nsite: {lat_deg: -30.0, h_m: 100}\noutput: {file: imu.csv}\n"
                   "motion: {kind: static, duration_s: 300, attitude_deg: {roll: 12, pitch: -8, yaw: -179.5}}\n"
                   "errors: {gyro: {bias_deg_h: [0.2, -0.25, 0.1]}, accel: {bias_ug: [15, -10, 20]}}\n"
                   "outliers: {probability: 1e-4, gyro_deg_s: 2.0, accel_mps2: 3.0}\n");
    ASSERT_EQ(inswb({"simulate", (dir_ / "s.yaml").string(), "-o", (dir_ / "sim").string()}).code, kExitOk);
    write_text(dir_ / "ref.csv", "t,roll,pitch,yaw\n0,12,-8,-179.5\n");
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::string log() { return (dir_ / "sim/imu.csv").string(); }
  static std::filesystem::path dir_;
};
std::filesystem::path AlignCli::dir_;

TEST_F(AlignCli, WritesTheThreeFilesWithTheAttitudeInsideTheTextbookLimits) {
  const auto out = dir_ / "a";
  const CliRun r = inswb({"align", log(), "--profile", imu500(), "--lat", "-30", "--height", "100", "--reference",
                          (dir_ / "ref.csv").string(), "-o", out.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("quiet base"));
  EXPECT_THAT(r.out, HasSubstr("boresight"));
  const auto j = read_json(out / "alignment.json");
  for (const char* key :
       {"schema_version", "roll_deg", "pitch_deg", "yaw_deg", "sigma_deg", "C_b_n", "method", "heading_observable",
        "predicted_sigma_deg", "coarse", "fine", "preprocessing", "errors_vs_reference", "provenance"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key :
       {"stop_time_s", "roll_deg", "pitch_deg", "yaw_deg", "window_s", "threshold_deg", "stopped_by_rule"})
    EXPECT_TRUE(j["coarse"].contains(key)) << key;
  EXPECT_TRUE(j["heading_observable"].get<bool>());
  EXPECT_TRUE(j["coarse"]["stopped_by_rule"].get<bool>());
  // Heading in [0, 360): −179.5° is 180.5°.
  const double yaw = j["yaw_deg"].get<double>();
  EXPECT_GE(yaw, 0.0);
  EXPECT_LT(yaw, 360.0);
  // Errors against the truth: within 3 of the textbook σ (bias floor + noise), from the same
  // numbers as notes/alignment-limits.md; the reported σ must not be below the bias floor.
  const double sy = j["predicted_sigma_deg"]["yaw"].get<double>(), sl = j["predicted_sigma_deg"]["roll"].get<double>();
  EXPECT_NEAR(wrap_pi(units::deg_to_rad(yaw - 180.5)), 0.0, units::deg_to_rad(3.0 * sy));
  EXPECT_NEAR(j["roll_deg"].get<double>(), 12.0, 3.0 * sl + 0.003);  // + the 1000 ppm scale prior at 12° of tilt
  EXPECT_NEAR(j["pitch_deg"].get<double>(), -8.0, 3.0 * sl + 0.003);
  EXPECT_GT(j["sigma_deg"]["yaw"].get<double>(), 0.95 * j["predicted_sigma_deg"]["heading_bias_floor"].get<double>());
  // The evaluation: final error = estimate − reference, wrapped; the coarse table has its stats.
  const auto& e = j["errors_vs_reference"];
  EXPECT_NEAR(e["final"]["yaw"].get<double>(), units::rad_to_deg(wrap_pi(units::deg_to_rad(yaw - 180.5))), 1e-9);
  for (const char* stage : {"coarse", "fine"})
    for (const char* angle : {"roll", "pitch", "yaw"})
      for (const char* stat : {"mean", "max", "std", "rmse"})
        EXPECT_TRUE(e[stage][angle].contains(stat)) << stage << angle << stat;
  EXPECT_GT(j["preprocessing"]["samples_replaced"].get<int>(), 0);
  // alignment.csv: coarse rows at 10 Hz until the stop, then fine rows; preprocessing.csv decimated.
  std::ifstream csv(out / "alignment.csv");
  std::string line;
  int rows = 0;
  bool header = false;
  while (std::getline(csv, line)) {
    if (line.rfind("#", 0) == 0) continue;
    if (!header) {
      EXPECT_THAT(line, HasSubstr("t_s,coarse_roll_deg"));
      EXPECT_THAT(line, HasSubstr("yaw_window_std_deg"));
      EXPECT_THAT(line, HasSubstr("fine_yaw_sigma_deg"));
      EXPECT_THAT(line, HasSubstr("yaw_error_deg"));
      header = true;
      continue;
    }
    ++rows;
  }
  EXPECT_NEAR(rows, 10 * (300 - 200 / 200),
              5);  // 10 Hz over 300 s less the 1 s filter's edges (201 taps at 200 Hz: 0.5 s each)
  EXPECT_TRUE(std::filesystem::exists(out / "preprocessing.csv"));
}

TEST_F(AlignCli, HeadingUnobservableNearThePoleLevelsAndExitsThreeOnlyWhenRequired) {
  const auto out = dir_ / "pole";
  write_text(dir_ / "pole.yaml",
             "schema_version: 1\nseed: 12\nrate_hz: 200\nprofile: " + imu500() +
                 "\nsite: {lat_deg: 89.5, h_m: 100}\noutput: {file: pole.csv}\n"
                 "motion: {kind: static, duration_s: 120, attitude_deg: {roll: 12, pitch: -8, yaw: 40}}\n");
  ASSERT_EQ(inswb({"simulate", (dir_ / "pole.yaml").string(), "-o", (dir_ / "pole_sim").string()}).code, kExitOk);
  const std::string pole_log = (dir_ / "pole_sim/pole.csv").string();
  // Levelling is always answered (DESIGN "alignment.json"): roll and pitch with their σ, the heading null.
  const CliRun r = inswb({"align", pole_log, "--profile", imu500(), "--lat", "89.5", "-o", out.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("levelled; heading is not observable"));
  nlohmann::json j = read_json(out / "alignment.json");
  EXPECT_FALSE(j["heading_observable"].get<bool>());
  EXPECT_EQ(j["status"], "levelled");
  EXPECT_TRUE(j["yaw_deg"].is_null());
  EXPECT_TRUE(j["sigma_deg"]["yaw"].is_null());
  EXPECT_NEAR(j["roll_deg"].get<double>(), 12.0, 3.0 * j["sigma_deg"]["roll"].get<double>() + 0.003);
  EXPECT_NEAR(j["pitch_deg"].get<double>(), -8.0, 3.0 * j["sigma_deg"]["pitch"].get<double>() + 0.003);
  const auto required = dir_ / "pole_required";
  const CliRun req =
      inswb({"align", pole_log, "--profile", imu500(), "--lat", "89.5", "--require-heading", "-o", required.string()});
  EXPECT_EQ(req.code, kExitNotEnoughData);
  EXPECT_THAT(req.err, HasSubstr("not observable"));
  EXPECT_FALSE(std::filesystem::exists(required / "alignment.json"));
  const CliRun forced =
      inswb({"align", pole_log, "--profile", imu500(), "--lat", "89.5", "--force-heading", "-o", out.string()});
  ASSERT_EQ(forced.code, kExitOk) << forced.err;
  j = read_json(out / "alignment.json");
  EXPECT_FALSE(j["heading_observable"].get<bool>());
  EXPECT_TRUE(j["heading_forced"].get<bool>());
  EXPECT_GT(j["sigma_deg"]["yaw"].get<double>(), 10.0) << "a forced heading carries its true, large sigma";
  // A log recorded at 30° S but aligned as if at the pole: the gyros see 13 deg/h of horizontal
  // Earth rate the site says is not there, and the consistency test names it.
  const CliRun wrong_site =
      inswb({"align", log(), "--profile", imu500(), "--lat", "89.5", "-o", (dir_ / "pole_wrong").string()});
  EXPECT_EQ(wrong_site.code, kExitNotEnoughData);
  EXPECT_THAT(wrong_site.err, HasSubstr("gyro bias"));
  // Consumer-grade gyros cannot find north at any latitude: levelled, and said why.
  const CliRun mems = inswb({"align", log(), "--profile",
                             (testsupport::source_dir() / "devices/profiles/generic_consumer_mems.yaml").string(),
                             "--lat", "23", "-o", (dir_ / "mems").string()});
  ASSERT_EQ(mems.code, kExitOk) << mems.err;
  EXPECT_THAT(mems.out, HasSubstr("cannot find north"));
}

TEST_F(AlignCli, BadInputIsNamedAndWritesNothing) {
  write_text(dir_ / "bad_ref.csv", "t,roll,pitch,yaw\n0,1,2,3\n0,1,2,3\n");
  const CliRun ref = inswb({"align", log(), "--profile", imu500(), "--lat", "-30", "--reference",
                            (dir_ / "bad_ref.csv").string(), "-o", (dir_ / "b1").string()});
  EXPECT_EQ(ref.code, kExitBadInput);
  EXPECT_THAT(ref.err, HasSubstr("bad_ref.csv:3"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "b1/alignment.json"));
  write_text(dir_ / "far_ref.csv", "t,roll,pitch,yaw\n5000,1,2,3\n5001,1,2,3\n");
  const CliRun far = inswb({"align", log(), "--profile", imu500(), "--lat", "-30", "--reference",
                            (dir_ / "far_ref.csv").string(), "-o", (dir_ / "b2").string()});
  EXPECT_EQ(far.code, kExitBadInput);
  EXPECT_THAT(far.err, HasSubstr("does not overlap"));
  // No site, no noise model, a log too short for coarse plus fine.
  EXPECT_EQ(inswb({"align", log(), "--profile", imu500(), "-o", (dir_ / "b3").string()}).code, kExitBadInput);
  // Nothing but the log: the white noise comes from the log, the bias prior is the widest grade's,
  // and heading is honestly not observable with it: the levelling alone, naming what would help.
  const CliRun nomodel = inswb({"align", log(), "--lat", "-30", "-o", (dir_ / "b4").string()});
  EXPECT_EQ(nomodel.code, kExitOk) << nomodel.err;
  EXPECT_THAT(nomodel.out, HasSubstr("give --grade"));
  EXPECT_TRUE(read_json(dir_ / "b4/alignment.json")["yaw_deg"].is_null());
  const CliRun shortlog =
      inswb({"align", log(), "--profile", imu500(), "--lat", "-30", "--end", "8", "-o", (dir_ / "b5").string()});
  EXPECT_EQ(shortlog.code, kExitNotEnoughData) << shortlog.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "b5/alignment.json"));
  write_text(dir_ / "noise.json", "{\"schema_version\": 1, \"axes\": {\"gyro_x\": {}}}");
  const CliRun noise =
      inswb({"align", log(), "--noise", (dir_ / "noise.json").string(), "--lat", "-30", "-o", (dir_ / "b6").string()});
  EXPECT_EQ(noise.code, kExitBadInput);
  EXPECT_THAT(noise.err, HasSubstr("noise.json: not an inswb noise.json"));
}

TEST_F(AlignCli, NoiseJsonOfTheAllanStageDrivesTheFilter) {
  // The IMU500 figures written as `inswb allan` would write them (SI), without a profile.
  nlohmann::json axes = nlohmann::json::object();
  for (const char* a : {"x", "y", "z"}) {
    axes[std::string("gyro_") + a]["terms"] = {{"white", {{"value", units::deg_rth_to_rad_s_rthz(0.007)}}},
                                               {"bias_instability", {{"value", units::deg_h_to_rad_s(0.3)}}}};
    axes[std::string("accel_") + a]["terms"] = {{"white", {{"value", units::mps_rth_to_mps2_rthz(0.0288)}}},
                                                {"bias_instability", {{"value", units::ug_to_mps2(20.0)}}}};
  }
  write_text(dir_ / "n.json", nlohmann::json{{"schema_version", 1}, {"axes", axes}}.dump());
  const CliRun r = inswb({"align", log(), "--noise", (dir_ / "n.json").string(), "--lat", "-30", "--height", "100",
                          "-o", (dir_ / "n").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto j = read_json(dir_ / "n/alignment.json");
  EXPECT_THAT(j["fine"]["model"].get<std::string>(), HasSubstr("noise.json"));
  EXPECT_NEAR(wrap_pi(units::deg_to_rad(j["yaw_deg"].get<double>() - 180.5)), 0.0,
              units::deg_to_rad(3.0 * j["sigma_deg"]["yaw"].get<double>()));
}

TEST_F(AlignCli, WithoutAModelTheWhiteNoiseComesFromTheLogAndTheBiasPriorFromTheGrade) {
  const CliRun r = inswb({"align", log(), "--lat", "-30", "--height", "100", "--grade", "tactical", "--force-heading",
                          "-o", (dir_ / "g").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("estimated from the log itself"));
  const auto j = read_json(dir_ / "g/alignment.json");
  const auto& m = j["model_sources"];
  EXPECT_THAT(m["gyro_white"].get<std::string>(), HasSubstr("estimated from the log"));
  EXPECT_THAT(m["gyro_bias_prior"].get<std::string>(), HasSubstr("tactical"));
  // The simulated IMU500 has the spec sheet's ARW 0.007 deg/sqrt(h) and VRW 0.0288 (m/s)/sqrt(h):
  // the first-difference estimate of 60 000 samples is within a few % (quantization adds a little).
  EXPECT_NEAR(m["gyro_white_rad_s_rthz"].get<double>() / units::deg_rth_to_rad_s_rthz(0.007), 1.0, 0.1);
  EXPECT_NEAR(m["accel_white_mps2_rthz"].get<double>() / units::mps_rth_to_mps2_rthz(0.0288), 1.0, 0.1);
  EXPECT_DOUBLE_EQ(m["gyro_bias_sigma_rad_s"].get<double>(), units::deg_h_to_rad_s(10.0));
  // Tactical-grade turn-on bias (10 deg/h) cannot find north: flagged, and the level is still given.
  EXPECT_FALSE(j["heading_observable"].get<bool>());
  EXPECT_NEAR(j["roll_deg"].get<double>(), 12.0, 0.1);
}

TEST_F(AlignCli, AnUnresolvedBiasInstabilityEntersThroughItsUpperBound) {
  nlohmann::json axes = nlohmann::json::object();
  for (const char* a : {"x", "y", "z"}) {
    axes[std::string("gyro_") + a]["terms"] = {
        {"white", {{"value", units::deg_rth_to_rad_s_rthz(0.007)}, {"identifiable", true}}},
        {"bias_instability", {{"value", 0.0}, {"hi", units::deg_h_to_rad_s(0.3)}, {"identifiable", false}}}};
    axes[std::string("accel_") + a]["terms"] = {{"white", {{"value", units::mps_rth_to_mps2_rthz(0.0288)}}},
                                                {"bias_instability", {{"value", units::ug_to_mps2(20.0)}}}};
  }
  write_text(dir_ / "nu.json", nlohmann::json{{"schema_version", 1}, {"axes", axes}}.dump());
  const CliRun r = inswb({"align", log(), "--noise", (dir_ / "nu.json").string(), "--lat", "-30", "--height", "100",
                          "-o", (dir_ / "nu").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto j = read_json(dir_ / "nu/alignment.json");
  EXPECT_NEAR(j["model_sources"]["gyro_bias_sigma_rad_s"].get<double>(), 2.5 * units::deg_h_to_rad_s(0.3), 1e-12);
}

TEST_F(AlignCli, DegreesPerSecondReadAsRadiansPerSecondIsRefusedUnlessForced) {
  // The same log with its gyro columns in deg/s but the header saying rad/s.
  std::ifstream in(log());
  std::ofstream out(dir_ / "degs.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') {
      out << line << '\n';
      continue;
    }
    std::stringstream ss(line);
    std::string cell;
    for (int c = 0; std::getline(ss, cell, ','); ++c) {
      out << (c ? "," : "");
      if (c >= 1 && c <= 3)
        out << std::setprecision(17) << units::rad_to_deg(std::stod(cell));
      else
        out << cell;
    }
    out << '\n';
  }
  out.close();
  const CliRun r = inswb(
      {"align", (dir_ / "degs.csv").string(), "--profile", imu500(), "--lat", "-30", "-o", (dir_ / "d").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("deg/s read as rad/s (use --gyro-unit deg/s)"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "d/alignment.json"));
  // Forced through, the mix-up is caught again downstream: 57 × the Earth rate is no bias the
  // filter can hold within its prior, so its consistency test gives no result.
  const CliRun forced = inswb({"align", (dir_ / "degs.csv").string(), "--profile", imu500(), "--lat", "-30", "--force",
                               "--force-heading", "-o", (dir_ / "d").string()});
  EXPECT_EQ(forced.code, kExitNotEnoughData) << forced.err;
  EXPECT_THAT(forced.err, HasSubstr("--force overrides"));
  EXPECT_THAT(forced.err, HasSubstr("consistency test"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "d/alignment.json"));
  const CliRun fixed = inswb({"align", (dir_ / "degs.csv").string(), "--profile", imu500(), "--lat", "-30",
                              "--gyro-unit", "deg/s", "-o", (dir_ / "d2").string()});
  EXPECT_EQ(fixed.code, kExitBadInput) << "the header's [rad/s] and --gyro-unit disagree: named, not guessed";
}

TEST(RealDataAlignCli, UncalibratedMpu9150LevelsItsRestAndRefusesItsHandRotations) {
  // shared/data/calib/mikoff_mpu9150: five real MPU-9150s, 100 Hz, gyro turn-on biases of 1–3 °/s
  // (the mean rate at rest), a 6.5 s rest, then rotations by hand from 7 s on.
  INSWB_SHARED_DATA_OR_SKIP(file, "calib/mikoff_mpu9150/imu0.log");
  const auto dir = testsupport::temp_dir("align_mpu9150");
  const std::vector<std::string> common = {"--columns", "ax,ay,az,gx,gy,gz", "--rate", "100", "--lat",
                                           "55.75",     "--height",          "150"};
  std::vector<std::string> rest = {"align", file.string(), "--end", "6.5", "-o", (dir / "rest").string()};
  rest.insert(rest.end(), common.begin(), common.end());
  const CliRun r = inswb(rest);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("levelled; heading is not observable"));
  const auto j = read_json(dir / "rest/alignment.json");
  EXPECT_TRUE(j["yaw_deg"].is_null());
  EXPECT_TRUE(j["fine"]["gyro_bias_start"]["from_data"].get<bool>());
  // The level of a unit at rest is the direction of its mean f (read here by hand from the file):
  // roll = atan2(−f_y, −f_z), pitch = atan2(f_x, √(f_y² + f_z²)) for f = −C_n_b (0, 0, g).
  std::ifstream in(file);
  double f[3] = {0.0, 0.0, 0.0};
  int n = 0;
  for (double ax, ay, az, gx, gy, gz; n < 650 && (in >> ax >> ay >> az >> gx >> gy >> gz); ++n)
    f[0] += ax, f[1] += ay, f[2] += az;
  const double roll = units::rad_to_deg(std::atan2(-f[1], -f[2])),
               pitch = units::rad_to_deg(std::atan2(f[0], std::hypot(f[1], f[2])));
  EXPECT_NEAR(j["pitch_deg"].get<double>(), pitch, 0.5);
  EXPECT_NEAR(std::remainder(j["roll_deg"].get<double>() - roll, 360.0), 0.0, 1.0);
  // Uncalibrated accelerometers: the level σ carries the consumer grade's 40 mg (2.3°), never less.
  EXPECT_GT(j["sigma_deg"]["pitch"].get<double>(), 2.0);
  // The first 22 s hold three hand rotations: no static alignment, named as such.
  std::vector<std::string> moving = {"align", file.string(), "--end", "22", "-o", (dir / "moving").string()};
  moving.insert(moving.end(), common.begin(), common.end());
  const CliRun m = inswb(moving);
  EXPECT_EQ(m.code, kExitBadInput);
  EXPECT_THAT(m.err, HasSubstr("the base is not static"));
  EXPECT_FALSE(std::filesystem::exists(dir / "moving/alignment.json"));
  std::filesystem::remove_all(dir);
}

TEST(RealDataAlignCli, DisturbedLaserGyroVehicleGivesAStableHeadingOverConsecutiveWindows) {
  // shared/data/align/psins_lasergyro.imu: navigation grade in a vehicle with people moving. Each
  // 300 s window on its own: the inertial-frame coarse method, then the EKF; consecutive headings
  // must agree within 0.05° (issue 5; values in docs/alignment.md).
  INSWB_SHARED_DATA_OR_SKIP(file, "align/psins_lasergyro.imu");
  const auto dir = testsupport::temp_dir("align_psins");
  const std::string profile = (testsupport::source_dir() / "devices/profiles/psins_lasergyro.yaml").string();
  double previous = NAN;
  for (int w = 0; w < 1800; w += 300) {
    const auto out = dir / std::to_string(w);
    const CliRun r = inswb({"align", file.string(), "--profile", profile, "--start", std::to_string(w), "--end",
                            std::to_string(w + 300), "-o", out.string()});
    ASSERT_EQ(r.code, kExitOk) << r.err;
    EXPECT_THAT(r.out, HasSubstr("disturbed base"));
    const auto j = read_json(out / "alignment.json");
    EXPECT_EQ(j["coarse"]["method"], "inertial");
    const double yaw = j["yaw_deg"].get<double>();
    RecordProperty("heading_" + std::to_string(w), std::to_string(yaw));
    EXPECT_NEAR(yaw, 90.6, 0.2);  // the file header's yaw0 (PSINS ENU −90.6° is 90.6° from north)
    if (!std::isnan(previous)) {
      EXPECT_LT(std::abs(yaw - previous), 0.05) << "window " << w;
    }
    previous = yaw;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app
