// `inswb calibrate gyro` end to end: the EVO-20M session of datasets/ through its plan, the file
// DESIGN specifies, `inswb apply` consuming it, mismatches and missing runs named; and the
// table-free method on the real Xsens, MPU-9150 and imucal sessions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <inswb/app/exit_codes.hpp>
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

class GyroTableCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("gyro_cli");
    for (const char* ax : {"z", "x", "y"}) {
      const std::string scenario =
          (source_dir() / "datasets/scenarios" / (std::string("evo20m_gyro_run_") + ax + ".yaml")).string();
      ASSERT_EQ(inswb({"simulate", scenario, "-o", dir_.string()}).code, kExitOk);
    }
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::string log(const char* ax) { return (dir_ / (std::string("evo20m_run_") + ax + ".bin")).string(); }
  static std::string plan() { return (source_dir() / "datasets/plans/evo20m_3runs.yaml").string(); }
  static std::filesystem::path dir_;
};
std::filesystem::path GyroTableCli::dir_;

TEST_F(GyroTableCli, ThreeRunSessionGivesTheScenariosErrorsWithinSigma) {
  const auto out = dir_ / "cal";
  // Logs in any order: the plan names them.
  const CliRun r = inswb({"calibrate", "gyro", log("x"), log("z"), log("y"), "--plan", plan(), "--lat", "23.0293",
                          "--height", "30", "-o", out.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("3 table runs"));
  EXPECT_THAT(r.out, HasSubstr("nonlinearity"));
  const auto j = read_json(out / "gyro_calibration.json");
  for (const char* key : {"bias", "scale_factor", "misalignment", "correction_matrix", "sigma", "covariance",
                          "residual_rms_rad_s", "segments_used", "solver", "scale_factor_nonlinearity_ppm",
                          "scale_factor_asymmetry_ppm", "table", "runs", "provenance"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["sensor"], "gyro");
  EXPECT_EQ(j["segments_used"].size(), 39u);
  EXPECT_EQ(j["covariance"]["order"].size(), 12u);
  EXPECT_TRUE(j["table"]["azimuth_estimated"].get<bool>());
  // The scenarios' errors (datasets/scenarios/evo20m_gyro_run_*.yaml). The IMU500's flicker
  // (B = 0.3 °/h) wanders between runs; the σ, inflated by the fit's χ², must cover it.
  const double sf[3] = {300e-6, -200e-6, 150e-6};
  const double bias_deg_h[3] = {2.0, -1.5, 0.7};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j["scale_factor"][a].get<double>(), sf[a], 4.0 * j["sigma"]["scale_factor"][a].get<double>()) << a;
    EXPECT_NEAR(j["bias"][a].get<double>(), units::deg_h_to_rad_s(bias_deg_h[a]),
                5.0 * j["sigma"]["bias"][a].get<double>())
        << a;
  }
  EXPECT_NEAR(j["misalignment"][0][1].get<double>(), units::arcsec_to_rad(20.0),
              4.0 * j["sigma"]["misalignment"][0][1].get<double>());
  EXPECT_NEAR(j["misalignment"][2][0].get<double>(), units::arcsec_to_rad(-25.0),
              4.0 * j["sigma"]["misalignment"][2][0].get<double>());
  EXPECT_NEAR(j["table"]["zero_azimuth_deg"].get<double>(), 0.0,
              4.0 * j["table"]["zero_azimuth_sigma_deg"].get<double>());
  // inswb apply consumes it: the corrected z-up run reads the table rate + Ω sin L on −z.
  const CliRun ap = inswb({"apply", log("z"), "--calibration", (out / "gyro_calibration.json").string(), "-o",
                           (dir_ / "z_corrected.csv").string()});
  ASSERT_EQ(ap.code, kExitOk) << ap.err;
}

TEST_F(GyroTableCli, RawCountsWithoutAProfileTakeTheirScaleFromThePlansFastestPlateau) {
  // The same three runs as raw counts, 2000 counts per deg/s (1 count = 1.8 deg/h, below the Earth
  // rate) and no profile: the nominal comes from the data, the fit refines the scale factors
  // relative to it, and the scenario's errors are found within their sigma as in SI.
  const auto dir = dir_ / "counts";
  std::filesystem::create_directories(dir);
  for (const char* ax : {"z", "x", "y"}) {
    std::ifstream in(source_dir() / "datasets/scenarios" / (std::string("evo20m_gyro_run_") + ax + ".yaml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const auto replace = [&](const std::string& from, const std::string& to) {
      const auto at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    };
    replace("profile: ../../devices", "profile: " + (source_dir() / "devices").string());
    replace("output: {format: bin, file: evo20m_run_" + std::string(ax) + ".bin}",
            "output: {format: bin, file: evo20m_run_" + std::string(ax) + ".bin, gyro: counts}");
    replace("  gyro:\n", "  gyro:\n    sensitivity_counts_per_deg_s: 2000\n");
    write_text(dir / (std::string("run_") + ax + ".yaml"), text);
    ASSERT_EQ(inswb({"simulate", (dir / (std::string("run_") + ax + ".yaml")).string(), "-o", dir.string()}).code,
              kExitOk);
  }
  const auto counts_log = [&](const char* ax) { return (dir / (std::string("evo20m_run_") + ax + ".bin")).string(); };
  const CliRun r = inswb({"calibrate", "gyro", counts_log("z"), counts_log("x"), counts_log("y"), "--plan", plan(),
                          "--lat", "23.0293", "--height", "30", "-o", (dir / "cal").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.err, HasSubstr("nominal sensitivity"));
  const auto j = read_json(dir / "cal/gyro_calibration.json");
  EXPECT_THAT(j["nominal_sensitivity_source"].get<std::string>(), HasSubstr("from the data"));
  const double N = j["sensitivity_counts_per_rad_s"].get<double>();
  const double truth_N = 2000.0 * units::kRadToDeg;
  const double sf[3] = {300e-6, -200e-6, 150e-6};
  for (int a = 0; a < 3; ++a) {
    // What is measured is N (1 + S): it must match the truth's, within the fitted σ.
    const double measured = N * (1.0 + j["scale_factor"][a].get<double>()), truth = truth_N * (1.0 + sf[a]);
    EXPECT_NEAR(measured / truth - 1.0, 0.0, 4.0 * j["sigma"]["scale_factor"][a].get<double>()) << a;
  }
}

TEST_F(GyroTableCli, MismatchesAndMissingRunsAreNamedAndNothingIsWritten) {
  const auto out = dir_ / "bad";
  // Two logs for a three-run plan.
  const CliRun two =
      inswb({"calibrate", "gyro", log("z"), log("x"), "--plan", plan(), "--lat", "23", "-o", out.string()});
  EXPECT_EQ(two.code, kExitBadInput);
  EXPECT_THAT(two.err, HasSubstr("3 runs but 2 logs"));
  // A plan whose first plateau is 20 deg/s where the table turned at 10.
  std::ifstream in(plan());
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::size_t at = text.find("{rate_deg_s: 10, hold_s: 30}");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 28, "{rate_deg_s: 20, hold_s: 30}");
  write_text(dir_ / "wrong_plan.yaml", text);
  const CliRun wrong = inswb({"calibrate", "gyro", log("z"), log("x"), log("y"), "--plan",
                              (dir_ / "wrong_plan.yaml").string(), "--lat", "23", "-o", out.string()});
  EXPECT_EQ(wrong.code, kExitBadInput);
  EXPECT_THAT(wrong.err, HasSubstr("segment 1 (rate)"));
  EXPECT_THAT(wrong.err, HasSubstr("planned 20.000 deg/s"));
  // A plan with the z run only: the x and y gyros never turn about their axes.
  const std::size_t second = text.find("  - name: x_up");
  write_text(dir_ / "z_only.yaml", text.substr(0, second));
  const CliRun z_only = inswb(
      {"calibrate", "gyro", log("z"), "--plan", (dir_ / "z_only.yaml").string(), "--lat", "23", "-o", out.string()});
  EXPECT_EQ(z_only.code, kExitBadInput);  // the wrong plan's rate is in the z run too
  write_text(dir_ / "z_only_ok.yaml", [&] {
    std::ifstream p(plan());
    std::string t((std::istreambuf_iterator<char>(p)), {});
    return t.substr(0, t.find("  - name: x_up"));
  }());
  const CliRun one = inswb(
      {"calibrate", "gyro", log("z"), "--plan", (dir_ / "z_only_ok.yaml").string(), "--lat", "23", "-o", out.string()});
  EXPECT_EQ(one.code, kExitNotEnoughData);
  EXPECT_THAT(one.err, HasSubstr("x gyro"));
  EXPECT_FALSE(std::filesystem::exists(out / "gyro_calibration.json"));
  // No plan and no accelerometer calibration.
  const CliRun nocal = inswb({"calibrate", "gyro", log("z"), "--lat", "23", "-o", out.string()});
  EXPECT_EQ(nocal.code, kExitBadInput);
  EXPECT_THAT(nocal.err, HasSubstr("--accel-calibration"));
}

struct PoseResult {
  nlohmann::json j;
  std::string out;
};

PoseResult calibrate_pair(const std::vector<std::string>& accel_args, const std::vector<std::string>& gyro_args,
                          const std::filesystem::path& dir) {
  std::vector<std::string> a = {"calibrate", "accel"};
  a.insert(a.end(), accel_args.begin(), accel_args.end());
  a.insert(a.end(), {"-o", dir.string()});
  const CliRun ra = inswb(a);
  EXPECT_EQ(ra.code, kExitOk) << ra.err;
  std::vector<std::string> g = {"calibrate", "gyro"};
  g.insert(g.end(), gyro_args.begin(), gyro_args.end());
  g.insert(g.end(), {"--accel-calibration", (dir / "accel_calibration.json").string(), "-o", dir.string()});
  const CliRun rg = inswb(g);
  EXPECT_EQ(rg.code, kExitOk) << rg.err;
  return {rg.code == kExitOk ? read_json(dir / "gyro_calibration.json") : nlohmann::json(), rg.out};
}

TEST(RealDataGyroCli, XsensOfImuTkFromItsTwoFiles) {
  // imu_tk's Xsens: gyro and accelerometer in two files with the same time stamps; raw counts,
  // nominal 4770 counts/(rad/s) (data README). Site unknown: 45° N assumed.
  INSWB_SHARED_DATA_OR_SKIP(acc, "calib/imu_tk_xsens/xsens_acc.mat");
  INSWB_SHARED_DATA_OR_SKIP(gyr, "calib/imu_tk_xsens/xsens_gyro.mat");
  const auto dir = testsupport::temp_dir("gyro_xsens");
  const std::string profile = (source_dir() / "devices/profiles/xsens_mti_imutk.yaml").string();
  const PoseResult r = calibrate_pair(
      {acc.string(), "--format", "columns", "--columns", "t,ax,ay,az", "--profile", profile, "--lat", "45"},
      {gyr.string(), "--format", "columns", "--columns", "t,gx,gy,gz", "--accel-log", acc.string(), "--accel-columns",
       "t,ax,ay,az", "--profile", profile, "--lat", "45"},
      dir);
  ASSERT_FALSE(r.j.is_null());
  EXPECT_GE(r.j["poses"].get<int>(), 30);
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(r.j["scale_factor"][a].get<double>()), 0.01) << a;  // within 1 % of 4770
  // The gravity direction after each hand-made motion: several times closer once calibrated.
  EXPECT_LT(r.j["residual_rms_rad"].get<double>(), 0.3 * r.j["residual_rms_before_rad"].get<double>());
  RecordProperty("xsens", r.out);
  // Without the gyro's profile: the scale comes from the rotations between poses, the fit finds
  // the rest, and each axis' N (1 + S) matches the profile-based calibration (same data, same
  // minimum) to 1e-4.
  const CliRun raw = inswb({"calibrate",
                            "gyro",
                            gyr.string(),
                            "--format",
                            "columns",
                            "--columns",
                            "t,gx,gy,gz",
                            "--accel-log",
                            acc.string(),
                            "--accel-columns",
                            "t,ax,ay,az",
                            "--gyro-unit",
                            "counts",
                            "--accel-unit",
                            "counts",
                            "--lat",
                            "45",
                            "--accel-calibration",
                            (dir / "accel_calibration.json").string(),
                            "-o",
                            (dir / "raw").string()});
  ASSERT_EQ(raw.code, kExitOk) << raw.err;
  const auto jr = read_json(dir / "raw/gyro_calibration.json");
  EXPECT_THAT(jr["nominal_sensitivity_source"].get<std::string>(), HasSubstr("from the data"));
  for (int a = 0; a < 3; ++a) {
    const double with_profile =
        r.j["sensitivity_counts_per_rad_s"].get<double>() * (1.0 + r.j["scale_factor"][a].get<double>());
    const double from_data =
        jr["sensitivity_counts_per_rad_s"].get<double>() * (1.0 + jr["scale_factor"][a].get<double>());
    EXPECT_NEAR(from_data / with_profile, 1.0, 1e-4) << a;
  }
  // The two files must share their time stamps.
  write_text(dir / "short_acc.txt", "0.01 32768 32768 33183\n0.02 32768 32768 33183\n");
  const CliRun bad =
      inswb({"calibrate", "gyro", gyr.string(), "--format", "columns", "--columns", "t,gx,gy,gz", "--accel-log",
             (dir / "short_acc.txt").string(), "--accel-columns", "t,ax,ay,az", "--profile", profile, "--lat", "45",
             "--accel-calibration", (dir / "accel_calibration.json").string(), "-o", (dir / "b").string()});
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr("share their time stamps"));
  std::filesystem::remove_all(dir);
}

TEST(RealDataGyroCli, FiveMpu9150GiveConsistentPlausibleParameters) {
  // Five sensors of one type (data README): scale factors within a percent, misalignments of
  // tenths of a degree, and every session's gravity-direction misfit reduced.
  for (int i = 0; i < 5; ++i) {
    INSWB_SHARED_DATA_OR_SKIP(file, "calib/mikoff_mpu9150/imu" + std::to_string(i) + ".log");
    const auto dir = testsupport::temp_dir("gyro_mpu" + std::to_string(i));
    const std::vector<std::string> input = {
        file.string(), "--format", "columns",    "--columns", "ax,ay,az,gx,gy,gz", "--rate", "100",
        "--lat",       "55.75",    "--min-rest", "1"};
    const PoseResult r = calibrate_pair(input, input, dir);
    ASSERT_FALSE(r.j.is_null());
    for (int a = 0; a < 3; ++a) {
      EXPECT_LT(std::abs(r.j["scale_factor"][a].get<double>()), 0.01) << i << a;
      EXPECT_LT(std::abs(r.j["bias"][a].get<double>()), units::deg_to_rad(5.0))
          << i << a;  // MPU-9150: ±20 °/s tolerance, ~1 °/s typical
    }
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col)
        EXPECT_LT(std::abs(r.j["misalignment"][row][col].get<double>()), units::deg_to_rad(1.5)) << i;
    EXPECT_LT(r.j["residual_rms_rad"].get<double>(), 0.75 * r.j["residual_rms_before_rad"].get<double>()) << i;
    RecordProperty("mpu" + std::to_string(i), r.out);
    std::filesystem::remove_all(dir);
  }
}

TEST(RealDataGyroCli, ImucalFerrarisSessionWithItsPlanThenItsTurns) {
  // imucal's continuous Ferraris session (102.4 Hz, deg/s and m/s²): accelerometers with the
  // six-pose plan, then the gyros from the rotations between the rests (three 360° turns among them).
  INSWB_SHARED_DATA_OR_SKIP(file, "calib/imucal/example_ferraris_session.csv");
  const auto dir = testsupport::temp_dir("gyro_imucal");
  const std::vector<std::string> input = {
      file.string(), "--columns", "gx=gyr_x,gy=gyr_y,gz=gyr_z,ax=acc_x,ay=acc_y,az=acc_z",
      "--rate",      "102.4",     "--gyro-unit",
      "deg/s",       "--lat",     "49.6",
      "--min-rest",  "2"};
  std::vector<std::string> accel = input;
  accel.insert(accel.end(), {"--plan", (source_dir() / "datasets/plans/ferraris_6pose.yaml").string()});
  std::vector<std::string> gyro = input;
  gyro.insert(gyro.end(), {"--min-initial-rest", "2"});
  const PoseResult r = calibrate_pair(accel, gyro, dir);
  ASSERT_FALSE(r.j.is_null());
  EXPECT_LT(r.j["residual_rms_rad"].get<double>(), 0.5 * r.j["residual_rms_before_rad"].get<double>());
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(r.j["scale_factor"][a].get<double>()), 0.05) << a;  // a consumer MEMS: a few percent
  RecordProperty("imucal", r.out);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app

namespace inswb::app {
namespace {

TEST(FullSessionCli, CalibrationThenAllanThenAlignmentOnTheDemoUnit) {
  // datasets/demo: one simulated unit through the three stages (as `inswb demo` runs them).
  // The alignment consumes both calibration files and noise.json; with them the level errors
  // fall to the bias floor, without them the uncalibrated 150 µg and 0.8 °/h show.
  const auto dir = testsupport::temp_dir("full_session");
  const auto demo = source_dir() / "datasets/demo";
  for (const char* s : {"accel_12pos", "gyro_run_z", "gyro_run_x", "gyro_run_y", "allan_static", "imu500_static"})
    ASSERT_EQ(inswb({"simulate", (demo / (std::string(s) + ".yaml")).string(), "-o", (dir / "sim" / s).string()}).code,
              kExitOk)
        << s;
  const std::vector<std::string> site = {"--lat", "23.0293", "--lon", "120.2203", "--height", "30"};
  const auto with_site = [&](std::vector<std::string> a) {
    a.insert(a.end(), site.begin(), site.end());
    return a;
  };
  ASSERT_EQ(
      inswb(with_site({"calibrate", "accel", (dir / "sim/accel_12pos/accel_12pos.csv").string(), "-o", dir.string()}))
          .code,
      kExitOk);
  const CliRun g =
      inswb(with_site({"calibrate", "gyro", (dir / "sim/gyro_run_z/gyro_run_z.bin").string(),
                       (dir / "sim/gyro_run_x/gyro_run_x.bin").string(),
                       (dir / "sim/gyro_run_y/gyro_run_y.bin").string(), "--plan", (demo / "evo20m_plan.yaml").string(),
                       "--accel-calibration", (dir / "accel_calibration.json").string(), "-o", dir.string()}));
  ASSERT_EQ(g.code, kExitOk) << g.err;
  const std::string profile = (source_dir() / "devices/profiles/imu500.yaml").string();
  ASSERT_EQ(
      inswb({"allan", (dir / "sim/allan_static/allan_static.bin").string(), "--profile", profile, "-o", dir.string()})
          .code,
      kExitOk);
  write_text(dir / "ref.csv", "t,roll,pitch,yaw\n0,1.5,-0.8,75\n");
  const std::string log = (dir / "sim/imu500_static/imu500_static.csv").string();
  const CliRun cal = inswb(
      with_site({"align", log, "--profile", profile, "--calibration", (dir / "accel_calibration.json").string(),
                 "--calibration", (dir / "gyro_calibration.json").string(), "--noise", (dir / "noise.json").string(),
                 "--reference", (dir / "ref.csv").string(), "-o", (dir / "cal").string()}));
  ASSERT_EQ(cal.code, kExitOk) << cal.err;
  const CliRun raw = inswb(with_site({"align", log, "--profile", profile, "--noise", (dir / "noise.json").string(),
                                      "--reference", (dir / "ref.csv").string(), "-o", (dir / "raw").string()}));
  ASSERT_EQ(raw.code, kExitOk) << raw.err;
  const auto jc = read_json(dir / "cal/alignment.json"), jr = read_json(dir / "raw/alignment.json");
  EXPECT_THAT(jc["fine"]["model"].get<std::string>(), HasSubstr("calibration"));
  for (const char* angle : {"roll", "pitch", "yaw"}) {
    const double e = jc["errors_vs_reference"]["final"][angle].get<double>(), s = jc["sigma_deg"][angle].get<double>();
    EXPECT_LT(std::abs(e), 3.0 * s) << angle;
  }
  // The level error without calibration is the 150 µg bias over g (0.0009°) and more: calibration cuts it.
  const double level_cal = std::hypot(jc["errors_vs_reference"]["final"]["roll"].get<double>(),
                                      jc["errors_vs_reference"]["final"]["pitch"].get<double>());
  const double level_raw = std::hypot(jr["errors_vs_reference"]["final"]["roll"].get<double>(),
                                      jr["errors_vs_reference"]["final"]["pitch"].get<double>());
  EXPECT_LT(level_cal, level_raw);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app
