// Gyro calibration on the EVO-20M: the plan found in the log, the truth given back noise-free to
// solver precision, noisy within the reported σ (seeded runs), the azimuth estimated, the
// scale-factor nonlinearity and asymmetry read from the ± plateaus, and mismatches named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/calib/gyro_calibration.hpp>
#include <inswb/calib/gyro_poses.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"

namespace inswb::calib {
namespace {

using rotation_table::TableRun;
using rotation_table::TableSegment;
using ::testing::HasSubstr;
using testsupport::ScenarioBuilder;
using units::deg_to_rad;

const Geodetic kSite{deg_to_rad(23.0293), deg_to_rad(120.2203), 30.0};

TableRun run_with(const char* up, const char* zero, double lead_static_s) {
  TableRun r;
  r.mounting = rotation_table::mounting_from_axes(rotation_table::parse_signed_axis(up),
                                                  rotation_table::parse_signed_axis(zero));
  r.zero_azimuth_rad = deg_to_rad(30.0);
  const auto seg = [](TableSegment::Kind k, double dur, double rate_deg, double angle_deg) {
    TableSegment s;
    s.kind = k;
    s.duration_s = dur;
    s.rate_rad_s = deg_to_rad(rate_deg);
    s.angle_rad = deg_to_rad(angle_deg);
    return s;
  };
  using K = TableSegment::Kind;
  r.segments = {seg(K::kStatic, lead_static_s, 0, 0),
                seg(K::kRate, 20, 10, 0),
                seg(K::kStatic, 8, 0, 0),
                seg(K::kRate, 20, -10, 0),
                seg(K::kStatic, 8, 0, 0),
                seg(K::kRate, 15, 100, 0),
                seg(K::kStatic, 8, 0, 0),
                seg(K::kRate, 15, -100, 0),
                seg(K::kStatic, 8, 0, 0),
                seg(K::kTurn, 0, 20, 720),
                seg(K::kStatic, 8, 0, 0),
                seg(K::kTurn, 0, 20, -450),
                seg(K::kStatic, 15, 0, 0)};
  return r;
}

ImuCalibration truth_errors() {
  ImuCalibration e;
  e.gyro.bias = Eigen::Vector3d(units::deg_h_to_rad_s(2.0), units::deg_h_to_rad_s(-1.5), units::deg_h_to_rad_s(0.7));
  e.gyro.scale_factor = Eigen::Vector3d(300e-6, -200e-6, 150e-6);
  e.gyro.misalignment << 0, units::arcsec_to_rad(20), units::arcsec_to_rad(-15), units::arcsec_to_rad(10), 0,
      units::arcsec_to_rad(30), units::arcsec_to_rad(-25), units::arcsec_to_rad(5), 0;
  return e;
}

std::vector<GyroRun> session(bool noisy, std::uint64_t seed, double arw_deg_rth = 0.007, const Geodetic& site = kSite) {
  std::vector<GyroRun> runs;
  const char* ups[3][2] = {{"-z", "x"}, {"x", "y"}, {"y", "z"}};
  for (int i = 0; i < 3; ++i) {
    const Motion motion = rotation_table::table_motion(run_with(ups[i][0], ups[i][1], 25.0));
    ScenarioBuilder b;
    b.at_rate_hz(200)
        .at_site(site)
        .seed(seed + i)
        .moving(motion, Trajectory(motion).duration_s() + 5.0)
        .errors(truth_errors());
    if (noisy) b.gyro_arw_deg_rth(arw_deg_rth);
    const Simulation sim = simulate(b.config());
    GyroRun run;
    run.name = std::string("run_") + ups[i][0];
    run.plan = run_with(ups[i][0], ups[i][1], 18.0);  // the log has 7 s more rest before the plan
    run.segmentation = rotation_table::segment_run(sim.log, run.plan);
    runs.push_back(run);
  }
  return runs;
}

TEST(GyroSegmentation, FindsThePlanInTheLogWithItsOffset) {
  const std::vector<GyroRun> runs = session(true, 1);
  for (const auto& r : runs) {
    EXPECT_TRUE(r.segmentation.mismatches.empty())
        << r.name << ": " << r.segmentation.mismatches.front() << " offset " << r.segmentation.offset_s << " rms "
        << r.segmentation.profile_rms_rad_s;
    EXPECT_NEAR(r.segmentation.offset_s, 7.0, 0.1) << r.name;
    EXPECT_EQ(r.segmentation.windows.size(), 13u);
  }
}

TEST(GyroSegmentation, ALogThatDoesNotMatchItsPlanIsNamed) {
  TableRun flown = run_with("-z", "x", 20.0);
  flown.segments[1].rate_rad_s = deg_to_rad(20.0);  // the operator typed 20 instead of 10 deg/s
  SimulationConfig c =
      ScenarioBuilder().at_rate_hz(100).at_site(kSite).moving(rotation_table::table_motion(flown)).config();
  const Simulation sim = simulate(c);
  const rotation_table::RunSegmentation seg = rotation_table::segment_run(sim.log, run_with("-z", "x", 20.0));
  ASSERT_FALSE(seg.mismatches.empty());
  bool named = false;
  for (const auto& m : seg.mismatches) named = named || m.find("segment 1 (rate)") != std::string::npos;
  EXPECT_TRUE(named) << seg.mismatches.front();
  // Too short a log.
  c.duration_s = 30.0;
  const rotation_table::RunSegmentation short_seg =
      rotation_table::segment_run(simulate(c).log, run_with("-z", "x", 20.0));
  ASSERT_FALSE(short_seg.mismatches.empty());
  EXPECT_THAT(short_seg.mismatches.front(), HasSubstr("shorter than its plan"));
}

TEST(GyroCalibrationTable, NoiseFreeGivesTheTruthToSolverPrecisionAndTheAzimuth) {
  GyroTableOptions o;
  o.site = kSite;
  std::vector<GyroRun> runs = session(false, 1);
  for (auto& r : runs) r.plan.zero_azimuth_rad = 0.0;  // unknown to the fit: it starts at 0 and must find 30°
  const GyroCalibration g = calibrate_gyro_table(runs, o);
  ASSERT_TRUE(g.status.usable()) << g.status.message;
  const ImuCalibration t = truth_errors();
  EXPECT_LT((g.model.bias - t.gyro.bias).norm(), 1e-11);
  EXPECT_LT((g.model.scale_factor - t.gyro.scale_factor).norm(), 1e-9);
  EXPECT_LT((g.model.misalignment - t.gyro.misalignment).norm(), 1e-9);
  EXPECT_NEAR(g.azimuth_rad, deg_to_rad(30.0), 1e-6);
  EXPECT_LT(g.residual_rms_rad_s, 1e-10);
  // A linear gyro: no nonlinearity, no asymmetry (to solver precision).
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(g.sf_nonlinearity_ppm[a]), 1e-3) << a;
    EXPECT_LT(std::abs(g.sf_asymmetry_ppm[a]), 1e-3) << a;
  }
}

TEST(GyroCalibrationTable, AtThePoleTheAzimuthIsFlaggedUnobservableNotGivenASigmaOfZero) {
  // At 89.99° N the horizontal Earth rate is 0.0026 deg/h: under 0.007 deg/rt-h of ARW the
  // windows cannot fix the table's zero mark (conditional σ of tens of degrees).
  const Geodetic pole{deg_to_rad(89.99), 0.0, 0.0};
  GyroTableOptions o;
  o.site = pole;
  const GyroCalibration g = calibrate_gyro_table(session(true, 5, 0.007, pole), o);
  ASSERT_TRUE(g.status.usable()) << g.status.message;
  EXPECT_FALSE(g.azimuth_observable);
  EXPECT_FALSE(g.azimuth_estimated);
  EXPECT_TRUE(std::isnan(g.azimuth_sigma_rad));
  EXPECT_THAT(g.azimuth_note, HasSubstr("not observable"));
  // What the azimuth does not touch is still determined: the bias and scale factors, within 4σ.
  const ImuCalibration t = truth_errors();
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(g.model.bias[a] - t.gyro.bias[a]), 4.0 * g.sigma[a]) << a;
    EXPECT_LT(std::abs(g.model.scale_factor[a] - t.gyro.scale_factor[a]), 4.0 * g.sigma[3 + a]) << a;
  }
  // At the demo's 23° the same session fixes it, with a finite σ.
  GyroTableOptions mid;
  mid.site = kSite;
  const GyroCalibration m = calibrate_gyro_table(session(true, 5), mid);
  EXPECT_TRUE(m.azimuth_observable);
  EXPECT_GT(m.azimuth_sigma_rad, 0.0);
  EXPECT_LT(std::abs(m.azimuth_rad - deg_to_rad(30.0)), 4.0 * m.azimuth_sigma_rad);
}

TEST(GyroCalibrationTable, NoisyRunsGiveTheTruthWithinAnHonestSigma) {
  // 8 seeded sessions with IMU500 white noise: normalized errors of all 12 parameters, RMS ≈ 1.
  GyroTableOptions o;
  o.site = kSite;
  o.estimate_azimuth = false;
  const ImuCalibration t = truth_errors();
  double z2 = 0.0, zmax = 0.0;
  int n = 0;
  for (std::uint64_t seed = 10; seed < 18; ++seed) {
    const GyroCalibration g = calibrate_gyro_table(session(true, seed * 7), o);
    ASSERT_TRUE(g.status.usable()) << g.status.message;
    Eigen::Matrix<double, kGyroParams, 1> truth;
    truth << t.gyro.bias, t.gyro.scale_factor, t.gyro.misalignment(0, 1), t.gyro.misalignment(0, 2),
        t.gyro.misalignment(1, 0), t.gyro.misalignment(1, 2), t.gyro.misalignment(2, 0), t.gyro.misalignment(2, 1);
    Eigen::Matrix<double, kGyroParams, 1> est;
    est << g.model.bias, g.model.scale_factor, g.model.misalignment(0, 1), g.model.misalignment(0, 2),
        g.model.misalignment(1, 0), g.model.misalignment(1, 2), g.model.misalignment(2, 0), g.model.misalignment(2, 1);
    for (int i = 0; i < kGyroParams; ++i) {
      const double z = (est[i] - truth[i]) / g.sigma[i];
      z2 += z * z;
      zmax = std::max(zmax, std::abs(z));
      ++n;
    }
  }
  const double rms = std::sqrt(z2 / n);
  RecordProperty("z_rms", std::to_string(rms));
  // 96 values: the RMS of N(0, 1) lies in [0.80, 1.20] with 99 % probability.
  EXPECT_GT(rms, 0.75);
  EXPECT_LT(rms, 1.25);
  EXPECT_LT(zmax, 4.5);
}

TEST(GyroCalibrationTable, OneAxisTurnedOnlyIsRefusedWithTheAxisNamed) {
  GyroTableOptions o;
  o.site = kSite;
  std::vector<GyroRun> runs = session(false, 1);
  runs.resize(1);  // z only
  const GyroCalibration g = calibrate_gyro_table(runs, o);
  EXPECT_EQ(g.status.code, SolveStatus::Code::kInsufficientData);
  EXPECT_THAT(g.status.message, HasSubstr("x gyro"));
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

// A hand-held multi-position session: a 20 s rest, then 15 poses joined by rotations about
// every axis, as imu_tk records it.
Simulation pose_session(double lat_deg, bool noisy, std::uint64_t seed) {
  std::vector<Eigen::Matrix3d> att;
  std::vector<double> hold;
  const double poses[15][3] = {{0, 0, 0},    {90, 0, 0},      {180, 0, 30},   {-90, 0, 60},    {0, 90 - 1, 0},
                               {0, -89, 45}, {45, 30, 10},    {-45, 30, 100}, {135, -30, 200}, {-135, -30, 300},
                               {60, 60, 45}, {-60, -60, 135}, {30, -45, 250}, {170, 20, 80},   {10, 10, 10}};
  for (int i = 0; i < 15; ++i) {
    att.push_back(C_b_n_from_euler({deg_to_rad(poses[i][0]), deg_to_rad(poses[i][1]), deg_to_rad(poses[i][2])}));
    hold.push_back(i == 0 ? 20.0 : 6.0);
  }
  ScenarioBuilder b;
  b.at_rate_hz(200)
      .seed(seed)
      .at_site_deg(lat_deg)
      .moving(multi_position(att, hold, deg_to_rad(90.0), deg_to_rad(200.0)))
      .errors(truth_errors());
  if (noisy) b.gyro_arw_deg_rth(0.15).accel_white(units::ug_rthz_to_mps2_rthz(60.0));
  return simulate(b.config());
}

GyroPoseCalibration fit_poses(const Simulation& sim, double lat_deg) {
  StaticDetectionOptions d;
  const StaticDetection det = detect_static(sim.log, 8.0, d);
  GyroPosesOptions o;
  o.lat_rad = deg_to_rad(lat_deg);
  return calibrate_gyro_poses(sim.log, det.intervals, o);
}

TEST(GyroCalibrationPoses, NoiseFreeAtThePoleGivesTheTruth) {
  // At the pole the Earth rate is vertical, so the rest gives the bias exactly and the motions
  // carry the whole Earth rate. What remains is the integration itself: each sample's mean rate
  // taken as one rotation vector does not commute with the Earth rate turning in b, ≈ 1e-7 rad
  // over a motion.
  const GyroPoseCalibration g = fit_poses(pose_session(90.0, false, 1), 90.0);
  ASSERT_TRUE(g.status.usable()) << g.status.message;
  const ImuCalibration t = truth_errors();
  EXPECT_EQ(g.motions.size(), 14u);
  EXPECT_LT((g.model.bias - t.gyro.bias).norm(), 1e-10);  // (A − I) Ω with A good to 1e-7
  EXPECT_LT((g.model.scale_factor - t.gyro.scale_factor).norm(), 1e-6);
  EXPECT_LT((g.model.misalignment - t.gyro.misalignment).norm(), 1e-6);
}

TEST(GyroCalibrationPoses, NoisyMemsSessionsAreWithinAnHonestSigma) {
  // MEMS noise at 45°: the horizontal Earth rate (10.6 °/h) stays in the bias, inside its σ.
  const ImuCalibration t = truth_errors();
  double z2 = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const GyroPoseCalibration g = fit_poses(pose_session(45.0, true, seed * 13), 45.0);
    ASSERT_TRUE(g.status.usable()) << g.status.message;
    Eigen::Matrix<double, kGyroParams, 1> truth, est;
    truth << t.gyro.bias, t.gyro.scale_factor, t.gyro.misalignment(0, 1), t.gyro.misalignment(0, 2),
        t.gyro.misalignment(1, 0), t.gyro.misalignment(1, 2), t.gyro.misalignment(2, 0), t.gyro.misalignment(2, 1);
    est << g.model.bias, g.model.scale_factor, g.model.misalignment(0, 1), g.model.misalignment(0, 2),
        g.model.misalignment(1, 0), g.model.misalignment(1, 2), g.model.misalignment(2, 0), g.model.misalignment(2, 1);
    for (int i = 3; i < kGyroParams; ++i) {  // S and M; the bias σ is mostly the unknown Earth rate
      const double z = (est[i] - truth[i]) / g.sigma[i];
      z2 += z * z;
      ++n;
    }
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(est[i] - truth[i]), 3.0 * g.sigma[i]) << "bias " << i;
  }
  const double rms = std::sqrt(z2 / n);
  RecordProperty("z_rms_poses", std::to_string(rms));
  EXPECT_GT(rms, 0.6);  // 72 values: 99 % band about [0.78, 1.21]; the model floor widens it
  EXPECT_LT(rms, 1.35);
}

}  // namespace
}  // namespace inswb::calib
