// `inswb allan` end to end: the files DESIGN specifies, the values against truth.json, the exit
// codes of the spec check and of a log too short for what was asked.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <inswb/app/cli.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::write_text;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class AllanCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("allan_cli");
    // 40 minutes of the paper's IMU500 at 100 Hz (Table 1 noise from the profile).
    write_text(dir_ / "s.yaml", "schema_version: 1\nseed: 5\nrate_hz: 100\nprofile: " +
                                    (testsupport::source_dir() / "devices/profiles/imu500.yaml").string() +
                                    "\nsite: {lat_deg: 23.0}\noutput: {format: bin, file: imu.bin}\n"
                                    "motion: {kind: static, duration_s: 2400}\n");
    ASSERT_EQ(inswb({"simulate", (dir_ / "s.yaml").string(), "-o", (dir_ / "sim").string()}).code, kExitOk);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::filesystem::path dir_;
};
std::filesystem::path AllanCli::dir_;

TEST_F(AllanCli, WritesNoiseJsonAllanCsvAndKalibrYaml) {
  const auto out = dir_ / "a";
  const CliRun r = inswb({"allan", (dir_ / "sim/imu.bin").string(), "--profile",
                          (testsupport::source_dir() / "devices/profiles/imu500.yaml").string(), "-o", out.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("deg/rt-h"));
  EXPECT_THAT(r.out, HasSubstr("spec check"));
  const auto j = nlohmann::json::parse(read(out / "noise.json"));
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_DOUBLE_EQ(j["sample_rate_hz"].get<double>(), 100.0);
  EXPECT_NEAR(j["duration_s"].get<double>(), 2400.0, 1e-6);
  for (const char* axis : {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"}) {
    const auto& a = j["axes"][axis];
    ASSERT_TRUE(a.is_object()) << axis;
    for (const char* key : {"unit", "tau_s", "adev", "adev_lo", "adev_hi", "clusters", "terms"})
      EXPECT_TRUE(a.contains(key)) << key;
    for (const char* term : {"white", "bias_instability", "random_walk", "quantization", "rate_ramp"}) {
      for (const char* key : {"value", "lo", "hi", "identifiable"})
        EXPECT_TRUE(a["terms"][term].contains(key)) << term << key;
      EXPECT_FALSE(a["terms"][term]["value"].is_null());  // never NaN, never missing
    }
    EXPECT_EQ(a["tau_s"].size(), a["adev"].size());
  }
  // The white terms against the truth: ARW 0.007 deg/rt-h, VRW 0.0288 (m/s)/rt-h (paper Table 1),
  // within 3 of their own 1σ.
  const auto& w = j["axes"]["gyro_x"]["terms"]["white"];
  const double arw = units::deg_rth_to_rad_s_rthz(0.007);
  EXPECT_TRUE(w["identifiable"].get<bool>());
  EXPECT_NEAR(w["value"].get<double>(), arw, 3.0 * 0.5 * (w["hi"].get<double>() - w["lo"].get<double>()));
  const auto& v = j["axes"]["accel_z"]["terms"]["white"];
  EXPECT_NEAR(v["value"].get<double>(), units::mps_rth_to_mps2_rthz(0.0288),
              3.0 * 0.5 * (v["hi"].get<double>() - v["lo"].get<double>()));
  // Bias instability, 0.3 deg/h and 20 ug in Table 1, where the 40 min log resolves it.
  for (const auto& [axis, truth] :
       {std::pair<const char*, double>{"gyro_y", units::deg_h_to_rad_s(0.3)}, {"accel_y", units::ug_to_mps2(20.0)}}) {
    const auto& b = j["axes"][axis]["terms"]["bias_instability"];
    if (!b["identifiable"].get<bool>()) continue;
    EXPECT_NEAR(b["value"].get<double>(), truth, 3.0 * 0.5 * (b["hi"].get<double>() - b["lo"].get<double>())) << axis;
  }
  EXPECT_EQ(j["spec_check"].size(), 12u);  // 6 axes x (white, bias instability)
  EXPECT_EQ(j["provenance"]["inputs"][0]["sha256"].get<std::string>().size(), 64u);
  const std::string csv = read(out / "allan.csv");
  EXPECT_THAT(csv, HasSubstr("# inswb 0.1.0 allan"));
  EXPECT_THAT(csv, HasSubstr("\ntau_s,gyro_x_adev,gyro_x_lo,gyro_x_hi,gyro_y_adev"));
  const std::string yaml = read(out / "imu.yaml");
  for (const char* key : {"accelerometer_noise_density:", "accelerometer_random_walk:", "gyroscope_noise_density:",
                          "gyroscope_random_walk:", "update_rate: 100"})
    EXPECT_THAT(yaml, HasSubstr(key));
}

TEST_F(AllanCli, FailOnSpecExitsWithFour) {
  write_text(dir_ / "tight.yaml", "schema_version: 1\nname: tight\ngrade: navigation\ngyro: {arw_deg_rth: 0.001}\n");
  const CliRun r = inswb({"allan", (dir_ / "sim/imu.bin").string(), "--profile", (dir_ / "tight.yaml").string(),
                          "--fail-on-spec", "--axes", "gx", "-o", (dir_ / "b").string()});
  EXPECT_EQ(r.code, kExitSpecFailed) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("FAIL gyro_x white"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "b/noise.json"));  // the results are still written
}

// docs/allan.md "Confidence of the verdict": the level chosen is the level of every bound, recorded
// in noise.json, its spec lines and provenance, and named by every verdict of the text.
TEST_F(AllanCli, TheConfidenceLevelIsRecordedAndNamedByEveryVerdict) {
  const std::string profile = (testsupport::source_dir() / "devices/profiles/imu500.yaml").string();
  const auto allan = [&](const std::string& dir, std::vector<std::string> extra) {
    std::vector<std::string> args = {
        "allan", (dir_ / "sim/imu.bin").string(), "--profile", profile, "--axes", "gx,ay", "-o", (dir_ / dir).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return inswb(args);
  };
  const CliRun d = allan("c68", {});
  ASSERT_EQ(d.code, kExitOk) << d.err;
  const CliRun r = allan("c95", {"--confidence", "0.95"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto j68 = nlohmann::json::parse(read(dir_ / "c68/noise.json"));
  const auto j95 = nlohmann::json::parse(read(dir_ / "c95/noise.json"));
  EXPECT_EQ(j68["confidence"].get<double>(), 0.682689492137086);  // the default: the 1σ level, as before
  EXPECT_EQ(j95["confidence"].get<double>(), 0.95);
  EXPECT_EQ(j95["provenance"]["options"]["confidence"].get<double>(), 0.95);
  EXPECT_EQ(j68["provenance"]["options"]["confidence"].get<double>(), 0.682689492137086);
  ASSERT_EQ(j95["spec_check"].size(), 4u);  // 2 axes x (white, bias instability)
  for (const auto& l : j95["spec_check"]) EXPECT_EQ(l["confidence"].get<double>(), 0.95) << l["axis"];
  for (const auto& l : j68["spec_check"]) EXPECT_EQ(l["confidence"].get<double>(), 0.682689492137086);
  // The same curve and the same estimates, wider bounds.
  const auto &a68 = j68["axes"]["gyro_x"], &a95 = j95["axes"]["gyro_x"];
  EXPECT_EQ(a68["adev"], a95["adev"]);
  EXPECT_EQ(a68["terms"]["white"]["value"], a95["terms"]["white"]["value"]);
  for (std::size_t i = 0; i < a68["adev"].size(); ++i) {
    EXPECT_LT(a95["adev_lo"][i].get<double>(), a68["adev_lo"][i].get<double>()) << i;
    EXPECT_GT(a95["adev_hi"][i].get<double>(), a68["adev_hi"][i].get<double>()) << i;
  }
  EXPECT_GT(a95["terms"]["white"]["hi"].get<double>(), a68["terms"]["white"]["hi"].get<double>());
  // The text: the level of the check, and of every verdict line.
  EXPECT_THAT(r.out, HasSubstr("spec check at 95 % confidence"));
  EXPECT_THAT(d.out, HasSubstr("spec check at 68 % confidence"));
  std::size_t verdicts = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("    PASS ", 0) == 0 || line.rfind("    MARGINAL ", 0) == 0 || line.rfind("    FAIL ", 0) == 0) {
      ++verdicts;
      EXPECT_THAT(line, HasSubstr(" at 95 %: measured ")) << line;
    }
  EXPECT_EQ(verdicts, 4u) << r.out;
  // 0.68 is the word for the 1σ level.
  const CliRun w = allan("c68w", {"--confidence", "0.68"});
  ASSERT_EQ(w.code, kExitOk) << w.err;
  EXPECT_EQ(nlohmann::json::parse(read(dir_ / "c68w/noise.json"))["confidence"].get<double>(), 0.682689492137086);
}

TEST_F(AllanCli, AConfidenceLevelOtherThanTheFourIsRefused) {
  for (const char* bad : {"0.5", "0.683", "95", "0.975", "high", "", "0.95x"}) {
    const CliRun r = inswb({"allan", (dir_ / "sim/imu.bin").string(), "--axes", "gx", "--confidence", bad, "-o",
                            (dir_ / "cbad").string()});
    EXPECT_EQ(r.code, kExitBadInput) << bad << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("--confidence '" + std::string(bad) + "' is not one of: 0.68, 0.90, 0.95, 0.99"));
    EXPECT_FALSE(std::filesystem::exists(dir_ / "cbad/noise.json")) << bad;
  }
}

TEST_F(AllanCli, TooShortForWhatWasAskedExitsWithThreeAndSaysHowLongToRecord) {
  const CliRun r = inswb({"allan", (dir_ / "sim/imu.bin").string(), "--end", "30", "--axes", "gx", "--require",
                          "random_walk", "-o", (dir_ / "c").string()});
  EXPECT_EQ(r.code, kExitNotEnoughData);
  EXPECT_THAT(r.err, HasSubstr("record"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "c/noise.json"));
}

TEST_F(AllanCli, BadInputWritesNothing) {
  write_text(dir_ / "counts.csv", "t,gx[counts],gy[counts],gz[counts]\n0,1,2,3\n0.01,1,2,3\n");
  CliRun r = inswb({"allan", (dir_ / "counts.csv").string(), "-o", (dir_ / "d").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("raw counts"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "d/noise.json"));
  r = inswb({"allan", (dir_ / "sim/imu.bin").string(), "--statistic", "bogus", "-o", (dir_ / "d").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("--statistic 'bogus' is not one of"));
  r = inswb({"allan", (dir_ / "sim/imu.bin").string(), "--require", "colour", "-o", (dir_ / "d").string()});
  EXPECT_THAT(r.err, HasSubstr("--require 'colour'"));
}

TEST_F(AllanCli, LaserGyroOnADisturbedBaseIsRecognisedAsSuch) {
  // The PSINS navigation-grade log was recorded in a vehicle that never leaves its spot, with
  // people moving (data README). Its gyro deviations show the sway, not the sensor: a hump at
  // short tau that the IEEE model cannot follow (said in the notes), then, because the angle
  // excursions of a base that stays put are bounded, a slope of -1 at long tau.
  INSWB_SHARED_DATA_OR_SKIP(log, "align/psins_lasergyro.imu");
  const CliRun r = inswb({"allan", log.string(), "--profile",
                          (testsupport::source_dir() / "devices/profiles/psins_lasergyro.yaml").string(), "--axes",
                          "gx,gy,gz", "-o", (dir_ / "laser").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("the IEEE 952 model is rejected"));
  EXPECT_THAT(r.out, HasSubstr("the values read off the curve lead"));
  EXPECT_THAT(r.out, Not(HasSubstr("spectral line at")));  // sway, not a periodic motion
  const auto j = nlohmann::json::parse(read(dir_ / "laser/noise.json"));
  for (const auto& line : j["spec_check"]) {
    // Never a verdict that its own bounds contradict (issue 10 §3).
    if (line["verdict"] == "PASS") {
      EXPECT_LE(line["measured_hi"].get<double>(), line["limit"].get<double>()) << line.dump();
    }
    if (line["verdict"] == "FAIL") {
      EXPECT_GT(line["measured_lo"].get<double>(), line["limit"].get<double>()) << line.dump();
    }
    if (line["term"] == "bias_instability") {
      // The headline bias-instability bound never lies below the curve's floor / 0.664.
      const auto& dev = j["axes"][line["axis"].get<std::string>()]["adev"];
      double floor = 1e300;
      for (const auto& d : dev) floor = std::min(floor, d.get<double>());
      EXPECT_GE(line["measured_hi"].get<double>() * 1.0000001, floor / 0.6643) << line.dump();
    }
  }
  // Its strongest disturbances are motion by inspect's test (docs/inspect.md: 95 % static): Allan
  // characterizes the rest stretches only and says so. (Over the whole log, disturbances
  // included, the curve fell with a slope of -1 from 200 to 631 s; the longest rest is 417 s, so
  // the curve now ends at 200 s.)
  EXPECT_THAT(r.out, HasSubstr("note: motion: the log moves"));
  const auto& motion = j["data_check"]["motion"];
  EXPECT_TRUE(motion["checked"].get<bool>());
  EXPECT_GT(motion["moving_stretches"].get<int>(), 0);
  EXPECT_NEAR(motion["static_fraction"].get<double>(), 0.95, 0.01);
  // At most one rest stretch between two moving ones (fewer: a window is dropped on either side).
  EXPECT_LE(j["data_check"]["stretches"].size(), motion["moving_stretches"].get<std::size_t>() + 1);
  EXPECT_LE(j["data_check"]["tau_max_s"].get<double>(), 417.0 / 2.0);
}

// A log like a Phidgets bag turned by hand about z (250 Hz, 10 moving stretches): consumer MEMS
// noise, turns of 40 to 120 deg at up to 90 deg/s. (The bag itself is not in ../shared/data.)
SimulationConfig hand_turned(int turns, double hold_s, std::uint64_t seed) {
  SimulationConfig c;
  c.rate_hz = 250.0;
  c.seed = seed;
  c.site = {units::deg_to_rad(45.0), 0.0, 0.0};
  c.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.3);
  c.gyro_noise.bias_instability = units::deg_h_to_rad_s(10.0);
  c.accel_noise.white = units::mps_rth_to_mps2_rthz(0.05);
  MotionSegment hold;
  hold.duration_s = hold_s;
  c.motion.segments.push_back(hold);
  for (int i = 0; i < turns; ++i) {
    MotionSegment turn;
    turn.kind = MotionSegment::Kind::kRotate;
    turn.angle_rad = units::deg_to_rad((i % 2 ? -1.0 : 1.0) * (40.0 + 20.0 * (i % 5)));
    turn.rate_rad_s = units::deg_to_rad(90.0);
    turn.accel_rad_s2 = units::deg_to_rad(150.0);
    c.motion.segments.push_back(turn);
    c.motion.segments.push_back(hold);
  }
  return c;
}

TEST_F(AllanCli, ALogTurnedByHandIsCharacterizedOverItsRestAndSaysSo) {
  // Holds of 6 s: the analysis drops a 1 s window on either side of every moving stretch.
  const Simulation sim = simulate(hand_turned(10, 6.0, 31));
  write_imu_log(sim.log, dir_ / "hand.csv", LogFormat::kCsv);
  const CliRun r = inswb({"allan", (dir_ / "hand.csv").string(), "-o", (dir_ / "hand").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("note: motion: the log moves (10 moving stretches")) << r.out;
  EXPECT_THAT(r.out, HasSubstr("characterized over its 11 rest stretches only"));
  const auto j = nlohmann::json::parse(read(dir_ / "hand/noise.json"));
  const auto& motion = j["data_check"]["motion"];
  EXPECT_EQ(motion["moving_stretches"].get<int>(), 10);
  EXPECT_EQ(motion["moving"].size(), 10u);
  EXPECT_LT(motion["rest_s"].get<double>(), 0.8 * j["duration_s"].get<double>());
  EXPECT_EQ(j["data_check"]["stretches"].size(), 11u);
  // Over the rest, gyro z is the sensor again: its white term is the truth within 3 of its own
  // sigma, and no rate random walk (absent from the truth) is claimed beyond 4 sigma of zero (over
  // the whole log the turns made it 1e5 deg/h/rt-h, "resolved").
  const auto& w = j["axes"]["gyro_z"]["terms"]["white"];
  EXPECT_TRUE(w["identifiable"].get<bool>());
  EXPECT_NEAR(w["value"].get<double>(), units::deg_rth_to_rad_s_rthz(0.3),
              3.0 * 0.5 * (w["hi"].get<double>() - w["lo"].get<double>()));
  const auto& k = j["axes"]["gyro_z"]["terms"]["random_walk"];
  if (k["identifiable"].get<bool>()) {
    const double p = std::pow(k["value"].get<double>(), 2), lo = std::pow(k["lo"].get<double>(), 2);
    EXPECT_LE(p, 4.0 * (p - lo)) << k.dump();
  }
}

TEST_F(AllanCli, ALogThatMostlyMovesExitsWithThreeAndSaysWhatTheAnalysisNeeds) {
  // Holds of 1.5 s: rest that the test sees (a tenth of the windows are quiet), none left once a
  // window is dropped on either side of each turn.
  const Simulation sim = simulate(hand_turned(40, 1.5, 32));
  write_imu_log(sim.log, dir_ / "moving.csv", LogFormat::kCsv);
  const CliRun r = inswb({"allan", (dir_ / "moving.csv").string(), "-o", (dir_ / "moving").string()});
  EXPECT_EQ(r.code, kExitNotEnoughData) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("rest is too little for Allan analysis"));
  EXPECT_THAT(r.err, HasSubstr("two decades of tau above the sample interval"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "moving/noise.json"));
}

}  // namespace
}  // namespace inswb::app

namespace inswb::app {
namespace {

TEST(CalibrateAccelCli, TwelvePoseSessionWritesTheCalibrationFile) {
  const auto dir = testsupport::temp_dir("calibrate_cli");
  // The dataset's session, white noise only, so that the truth is the constant bias.
  write_text(dir / "s.yaml",
             "schema_version: 1\nseed: 4\nrate_hz: 200\nsite: {lat_deg: 23.0293, h_m: 30}\noutput: {file: acc.csv}\n"
             "motion:\n  kind: multi_position\n  poses:\n"
             "    - {roll_deg: 0, pitch_deg: 0, yaw_deg: 0, hold_s: 15}\n    - {roll_deg: 180, pitch_deg: 0, yaw_deg: "
             "0, hold_s: 15}\n"
             "    - {roll_deg: 90, pitch_deg: 0, yaw_deg: 0, hold_s: 15}\n    - {roll_deg: -90, pitch_deg: 0, yaw_deg: "
             "0, hold_s: 15}\n"
             "    - {roll_deg: 0, pitch_deg: 89, yaw_deg: 0, hold_s: 15}\n    - {roll_deg: 0, pitch_deg: -89, yaw_deg: "
             "0, hold_s: 15}\n"
             "    - {roll_deg: 45, pitch_deg: 30, yaw_deg: 10, hold_s: 15}\n    - {roll_deg: -45, pitch_deg: 30, "
             "yaw_deg: 100, hold_s: 15}\n"
             "    - {roll_deg: 135, pitch_deg: -30, yaw_deg: 200, hold_s: 15}\n    - {roll_deg: -135, pitch_deg: -30, "
             "yaw_deg: 300, hold_s: 15}\n"
             "    - {roll_deg: 60, pitch_deg: 60, yaw_deg: 45, hold_s: 15}\n    - {roll_deg: -60, pitch_deg: -60, "
             "yaw_deg: 135, hold_s: 15}\n"
             "errors: {accel: {bias_ug: [350, -210, 480], scale_factor_ppm: [800, -650, 300],\n"
             "  misalignment_arcsec: [[0, 0, 0], [45, 0, 0], [-30, 60, 0]]}}\n"
             "noise: {accel: {vrw_mps_rth: 0.0288}}\n");
  ASSERT_EQ(inswb({"simulate", (dir / "s.yaml").string(), "-o", (dir / "sim").string()}).code, kExitOk);
  const CliRun r = inswb({"calibrate", "accel", (dir / "sim/acc.csv").string(), "--lat", "23.0293", "--height", "30",
                          "-o", (dir / "out").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("12 static poses"));
  const auto j = nlohmann::json::parse(read(dir / "out/accel_calibration.json"));
  for (const char* key : {"bias", "scale_factor", "misalignment", "correction_matrix", "sigma", "covariance",
                          "residual_rms_mps2", "segments_used", "solver", "provenance"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["segments_used"].size(), 12u);
  EXPECT_EQ(j["covariance"]["order"].size(), 9u);
  const double truth[3] = {350, -210, 480};
  for (int a = 0; a < 3; ++a) {
    const double b = j["bias"][a].get<double>(), s = j["sigma"]["bias"][a].get<double>();
    EXPECT_NEAR(b, units::ug_to_mps2(truth[a]), 4.0 * s) << a;
  }
  EXPECT_NEAR(j["scale_factor"][0].get<double>(), 800e-6, 4.0 * j["sigma"]["scale_factor"][0].get<double>());
  // Too few poses: exit 3 with the reason; and no site: exit 2.
  const CliRun few = inswb({"calibrate", "accel", (dir / "sim/acc.csv").string(), "--lat", "23", "--end", "60", "-o",
                            (dir / "few").string()});
  EXPECT_EQ(few.code, kExitNotEnoughData);
  EXPECT_THAT(few.err, HasSubstr("static poses"));
  EXPECT_FALSE(std::filesystem::exists(dir / "few/accel_calibration.json"));
  EXPECT_EQ(inswb({"calibrate", "accel", (dir / "sim/acc.csv").string(), "-o", (dir / "x").string()}).code,
            kExitBadInput);
  // inswb apply: after correction every pose has |f| = g to the noise of its mean.
  const CliRun ap = inswb({"apply", (dir / "sim/acc.csv").string(), "--calibration",
                           (dir / "out/accel_calibration.json").string(), "-o", (dir / "corrected.csv").string()});
  ASSERT_EQ(ap.code, kExitOk) << ap.err;
  const CliRun again = inswb({"calibrate", "accel", (dir / "corrected.csv").string(), "--lat", "23.0293", "--height",
                              "30", "-o", (dir / "again").string()});
  ASSERT_EQ(again.code, kExitOk) << again.err;
  const auto j2 = nlohmann::json::parse(read(dir / "again/accel_calibration.json"));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j2["bias"][a].get<double>(), 0.0, 4.0 * j2["sigma"]["bias"][a].get<double>())
        << a;  // nothing left to correct
    EXPECT_NEAR(j2["scale_factor"][a].get<double>(), 0.0, 4.0 * j2["sigma"]["scale_factor"][a].get<double>()) << a;
  }
  EXPECT_LT(j2["residual_rms_before_mps2"].get<double>(), 2.0 * j["residual_rms_mps2"].get<double>());
  // A calibration made from SI data does not apply to counts, and a broken file is named.
  write_text(dir / "bad.json", "{\"schema_version\": 1, \"sensor\": \"accelerometer\"}");
  const CliRun bad = inswb({"apply", (dir / "sim/acc.csv").string(), "--calibration", (dir / "bad.json").string(), "-o",
                            (dir / "b.csv").string()});
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr("bad.json: not an inswb calibration file"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app

namespace inswb::app {
namespace {

TEST(CalibrateAccelCli, ImucalSixPoseSessionNeedsAndUsesItsPlan) {
  INSWB_SHARED_DATA_OR_SKIP(log, "calib/imucal/annotated_session.csv");
  const auto dir = testsupport::temp_dir("plan_cli");
  const std::vector<std::string> base = {"calibrate",
                                         "accel",
                                         log.string(),
                                         "--columns",
                                         "ax=acc_x,ay=acc_y,az=acc_z,gx=gyr_x,gy=gyr_y,gz=gyr_z",
                                         "--rate",
                                         "204.8",
                                         "--profile",
                                         (testsupport::source_dir() / "devices/profiles/imucal_mems.yaml").string(),
                                         "--lat",
                                         "49.6",
                                         "--height",
                                         "300",
                                         "--min-rest",
                                         "1",
                                         "-o",
                                         dir.string()};
  EXPECT_EQ(inswb(base).code, kExitNotEnoughData);  // six poses, nine unknowns
  std::vector<std::string> planned = base;
  planned.insert(planned.end(),
                 {"--plan", (testsupport::source_dir() / "datasets/plans/ferraris_6pose.yaml").string()});
  const CliRun r = inswb(planned);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto j = nlohmann::json::parse(read(dir / "accel_calibration.json"));
  EXPECT_EQ(j["segments_used"].size(), 6u);
  EXPECT_TRUE(j.contains("fixture_rotation_rad"));
  EXPECT_LT(j["residual_rms_mps2"].get<double>(), 0.2 * j["residual_rms_before_mps2"].get<double>());
  write_text(dir / "bad_plan.yaml", "schema_version: 1\nposes: [{name: a, up: q}]\n");
  planned.back() = (dir / "bad_plan.yaml").string();
  EXPECT_EQ(inswb(planned).code, kExitBadInput);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app
