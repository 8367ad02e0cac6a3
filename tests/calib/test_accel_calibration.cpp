// Accelerometer calibration against simulated sessions of known truth, and on real logs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <inswb/calib/accel_calibration.hpp>
#include <inswb/calib/accel_stage.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"
#include "shared_data.hpp"

namespace inswb::calib {
namespace {

using units::deg_to_rad;

// Twelve poses: each axis up and down, and six tilted (datasets/scenarios/imu500_accel_12pos.yaml).
Motion twelve_poses() {
  const double poses[12][3] = {{0, 0, 0},       {180, 0, 0},      {90, 0, 0},   {-90, 0, 0},
                               {0, 89, 0},      {0, -89, 0},      {45, 30, 10}, {-45, 30, 100},
                               {135, -30, 200}, {-135, -30, 300}, {60, 60, 45}, {-60, -60, 135}};
  std::vector<Eigen::Matrix3d> C;
  for (const auto& p : poses) C.push_back(C_b_n_from_euler({deg_to_rad(p[0]), deg_to_rad(p[1]), deg_to_rad(p[2])}));
  return multi_position(C, std::vector<double>(12, 20.0), deg_to_rad(30), deg_to_rad(90));
}

// imucal's annotated session (data README): raw counts at 204.8 Hz, foreign column names.
ReadOptions imucal_read_options() {
  ReadOptions r;
  r.columns = parse_column_spec("ax=acc_x,ay=acc_y,az=acc_z,gx=gyr_x,gy=gyr_y,gz=gyr_z");
  r.rate_hz = 204.8;
  r.accel_unit = AccelUnit::kCounts;
  r.gyro_unit = GyroUnit::kCounts;
  return r;
}

TriadModel truth_model(double sensitivity) {
  TriadModel t;
  t.bias = Eigen::Vector3d(350, -210, 480) * units::ug_to_mps2(1.0) * sensitivity;
  t.scale_factor = Eigen::Vector3d(800e-6, -650e-6, 300e-6);
  t.misalignment(1, 0) = units::arcsec_to_rad(45);
  t.misalignment(2, 0) = units::arcsec_to_rad(-30);
  t.misalignment(2, 1) = units::arcsec_to_rad(60);
  t.sensitivity = sensitivity;
  return t;
}

SimulationConfig session(double vrw_mps_rth, std::uint64_t seed) {
  return testsupport::ScenarioBuilder()
      .at_rate_hz(200)
      .at_site_deg(23.0, 120.2, 30.0)
      .moving(twelve_poses())
      .accel_errors(truth_model(1.0))
      .accel_vrw_mps_rth(vrw_mps_rth)
      .gyro_arw_deg_rth(0.007)
      .seed(seed)
      .config();
}

AccelCalibrationOptions options_for(const Simulation& sim) {
  AccelCalibrationOptions o;
  o.g_mps2 = sim.truth.reference.g_mps2;
  return o;
}

Eigen::Matrix<double, 9, 1> params(const TriadModel& m) {
  Eigen::Matrix<double, 9, 1> p;
  p << m.bias, m.scale_factor, m.misalignment(1, 0), m.misalignment(2, 0), m.misalignment(2, 1);
  return p;
}

TEST(AccelCalibration, NoiseFreeSessionGivesTheTruthToSolverPrecision) {
  const Simulation sim = simulate(session(0.0, 1));
  const AccelSession s = calibrate_accel_auto(sim.log, options_for(sim), {});
  ASSERT_TRUE(s.calibration.status.usable()) << s.calibration.status.message;
  EXPECT_EQ(s.detection.intervals.size(), 12u);
  const auto est = params(s.calibration.model), truth = params(sim.log.size() ? truth_model(1.0) : TriadModel{});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(est[i], truth[i], 1e-9) << accel_parameter_name(i);  // m/s²
  for (int i = 3; i < 9; ++i) EXPECT_NEAR(est[i], truth[i], 1e-9) << accel_parameter_name(i);  // dimensionless
  EXPECT_LT(s.calibration.residual_rms_mps2, 1e-9);
  EXPECT_GT(s.calibration.residual_rms_before_mps2, 1e-3);  // uncalibrated, the poses disagree by mg
}

TEST(AccelCalibration, NoisySessionWithinSigmaAndSigmaHonestOverSeeds) {
  // IMU500 VRW 0.0288 (m/s)/√h. Over 20 seeds the normalised errors (estimate − truth)/σ must have
  // an RMS near 1: [0.6, 1.5] holds with margin for 20 × 9 values (σ of the RMS ≈ 0.05).
  double sum2 = 0.0;
  int count = 0;
  for (int seed = 0; seed < 20; ++seed) {
    const Simulation sim = simulate(session(0.0288, 100 + seed));
    const AccelSession s = calibrate_accel_auto(sim.log, options_for(sim), {});
    ASSERT_TRUE(s.calibration.status.usable()) << s.calibration.status.message;
    const auto est = params(s.calibration.model), truth = params(truth_model(1.0));
    for (int i = 0; i < 9; ++i) {
      const double z = (est[i] - truth[i]) / s.calibration.sigma[i];
      EXPECT_LT(std::abs(z), 5.0) << accel_parameter_name(i) << " seed " << seed;
      sum2 += z * z;
      ++count;
    }
  }
  const double rms = std::sqrt(sum2 / count);
  RecordProperty("normalised_error_rms", std::to_string(rms));
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.5);
}

TEST(AccelCalibration, RawCountsAreCalibratedAgainstTheNominalSensitivity) {
  SimulationConfig c = session(0.0, 2);
  const double N = 2048.0 / units::kStandardGravity;  // 2048 LSB/g
  c.errors.accel = truth_model(N);
  c.errors.accel.bias += Eigen::Vector3d(30, -12, 7);  // counts of offset
  c.accel_output = Signal::kCounts;
  const Simulation sim = simulate(c);
  AccelCalibrationOptions o = options_for(sim);
  o.sensitivity = N;
  const AccelSession s = calibrate_accel_auto(sim.log, o, {});
  ASSERT_TRUE(s.calibration.status.usable()) << s.calibration.status.message;
  // Whole counts quantize each pose mean to about 1/(2048·√4000) g: the scale factors come back
  // to a few ppm, the biases to a fraction of a count.
  EXPECT_NEAR(s.calibration.model.scale_factor.x(), 800e-6, 20e-6);
  EXPECT_NEAR(s.calibration.model.bias.x(), c.errors.accel.bias.x(), 0.5);
  EXPECT_LT(s.calibration.residual_rms_mps2, 1e-3);
}

TEST(AccelCalibration, TooFewOrDegeneratePosesAreRefusedWithTheReason) {
  const Simulation sim = simulate(session(0.0288, 3));
  StaticDetection d = detect_static(sim.log, 8.0, {});
  ASSERT_EQ(d.intervals.size(), 12u);
  std::vector<StaticInterval> few(d.intervals.begin(), d.intervals.begin() + 6);
  EXPECT_EQ(calibrate_accel(few, options_for(sim)).status.code, SolveStatus::Code::kInsufficientData);
  // Only the z-up/z-down and x-up/x-down... poses 0 and 1 (z), 4 and 5 (x): y never sees gravity.
  std::vector<StaticInterval> flat;
  for (int rep = 0; rep < 3; ++rep)
    for (int i : {0, 1, 4, 5}) flat.push_back(d.intervals[i]);
  const auto cal = calibrate_accel(flat, options_for(sim));
  EXPECT_EQ(cal.status.code, SolveStatus::Code::kInsufficientData);
  EXPECT_NE(cal.status.message.find("y axis"), std::string::npos) << cal.status.message;
}

TEST(AccelCalibrationRealData, FiveMpu9150SensorsGivePlausibleConsistentParameters) {
  INSWB_SHARED_DATA_OR_SKIP(first, "calib/mikoff_mpu9150/imu0.log");
  ReadOptions r;
  r.columns = parse_column_spec("ax,ay,az,gx,gy,gz");
  r.rate_hz = 100.0;
  for (int i = 0; i < 5; ++i) {
    const auto path = testsupport::shared_data_dir() / ("calib/mikoff_mpu9150/imu" + std::to_string(i) + ".log");
    const ImuLog log = read_imu_log(path, r);
    AccelCalibrationOptions o;
    o.g_mps2 = site_reference({deg_to_rad(55.75), 0.0, 150.0}).g_mps2;  // site not given; 55.75° N assumed (±0.2 % g)
    StaticDetectionOptions d;
    d.min_duration_s = 1.0;  // hand-held poses of 1–3 s (data README)
    const AccelSession s = calibrate_accel_auto(log, o, d);
    ASSERT_TRUE(s.calibration.status.usable()) << path << ": " << s.calibration.status.message;
    const auto& m = s.calibration.model;
    RecordProperty("imu" + std::to_string(i), "poses " + std::to_string(s.detection.intervals.size()) + " rms before " +
                                                  std::to_string(s.calibration.residual_rms_before_mps2) + " after " +
                                                  std::to_string(s.calibration.residual_rms_mps2));
    EXPECT_GE(s.detection.intervals.size(), 15u) << path;           // 22–26 rotations, each followed by a rest
    EXPECT_LT(m.scale_factor.cwiseAbs().maxCoeff(), 0.02) << path;  // MEMS: a few tenths of a percent to 1 %
    EXPECT_LT(units::rad_to_deg(m.misalignment.cwiseAbs().maxCoeff()), 1.0) << path;
    EXPECT_LT(m.bias.cwiseAbs().maxCoeff(), 1.0) << path;  // under 0.1 g
    EXPECT_LT(s.calibration.residual_rms_mps2, 0.5 * s.calibration.residual_rms_before_mps2) << path;
  }
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

TEST(AccelCalibrationRealData, XsensRawCountsOfImuTk) {
  // shared/data/calib/imu_tk_xsens: 16-bit counts, mid-scale 32768, about 415 counts per m/s²,
  // about 37 hand-placed poses (data README). Site unknown: 45° N assumed (±0.3 % of g).
  INSWB_SHARED_DATA_OR_SKIP(file, "calib/imu_tk_xsens/xsens_acc.mat");
  ReadOptions r;
  r.columns = parse_column_spec("t,ax,ay,az");
  r.accel_unit = AccelUnit::kCounts;
  const ImuLog log = read_imu_log(file, r);
  AccelCalibrationOptions o;
  o.g_mps2 = site_reference({deg_to_rad(45.0), 0.0, 0.0}).g_mps2;
  o.sensitivity = 415.0;
  o.initial_bias = Eigen::Vector3d::Constant(32768.0);
  const AccelSession s = calibrate_accel_auto(log, o, {});
  ASSERT_TRUE(s.calibration.status.usable()) << s.calibration.status.message;
  EXPECT_GE(s.detection.intervals.size(), 30u);
  EXPECT_LT(s.calibration.model.scale_factor.cwiseAbs().maxCoeff(), 0.01);                       // within 1 % of 415
  EXPECT_LT((s.calibration.model.bias - o.initial_bias).cwiseAbs().maxCoeff(), 0.05 * 32768.0);  // near mid-scale
  EXPECT_LT(s.calibration.residual_rms_mps2, units::ug_to_mps2(300.0));
  EXPECT_GT(s.calibration.residual_rms_before_mps2, 100.0 * s.calibration.residual_rms_mps2);
  // A 0.3 % error in the assumed g moves only the common scale, not the pose residuals.
  o.g_mps2 *= 1.003;
  EXPECT_NEAR(calibrate_accel_auto(log, o, {}).calibration.residual_rms_mps2, s.calibration.residual_rms_mps2,
              0.2 * s.calibration.residual_rms_mps2);
}

TEST(AccelCalibrationRealData, SixPoseFerrarisSessionNeedsKnownOrientations) {
  // imucal's annotated session has the six Ferraris poses: six equations cannot fix nine
  // unknowns without the orientations, and the refusal says so.
  INSWB_SHARED_DATA_OR_SKIP(file, "calib/imucal/annotated_session.csv");
  const ReadOptions r = imucal_read_options();
  AccelCalibrationOptions o;
  o.sensitivity = 2048.0 / units::kStandardGravity;
  StaticDetectionOptions d;
  d.min_duration_s = 1.0;
  const AccelSession s = calibrate_accel_auto(read_imu_log(file, r), o, d);
  EXPECT_EQ(s.calibration.status.code, SolveStatus::Code::kInsufficientData);
  EXPECT_NE(s.calibration.status.message.find("9 unknowns"), std::string::npos) << s.calibration.status.message;
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

// The six Ferraris poses: each body axis up, then down (f_b = g·up_b).
const Eigen::Vector3d kUps[6] = {Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                 -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};

// Fixture attitudes that put each up_b up (pitch +90° lifts x; roll −90° lifts y; roll 180° lifts z),
// and the body rotated in the fixture by δ: C_b_n = C_fixture_n · R(δ)ᵀ.
SimulationConfig six_pose_session(const Eigen::Vector3d& delta) {
  const EulerZyx fixture[6] = {{0, deg_to_rad(90), 0}, {0, deg_to_rad(-90), 0}, {deg_to_rad(-90), 0, 0},
                               {deg_to_rad(90), 0, 0}, {deg_to_rad(180), 0, 0}, {0, 0, 0}};
  const Eigen::Matrix3d R =
      delta.norm() > 0 ? rotation_about(delta.normalized(), delta.norm()) : Eigen::Matrix3d::Identity();
  SimulationConfig c;
  c.rate_hz = 100;
  // At h = 0 normal gravity is normal to the ellipsoid; above it, it tilts north (1.7e-6 m/s² at
  // 300 m), while these poses are set against the ellipsoid normal: a lab levels to the plumb line.
  c.site = {deg_to_rad(49.6), deg_to_rad(11.0), 0.0};
  std::vector<Eigen::Matrix3d> C;
  for (const auto& f : fixture) C.push_back(C_b_n_from_euler(f) * R.transpose());
  c.motion = multi_position(C, std::vector<double>(6, 10.0), deg_to_rad(45), 0.0);
  c.errors.accel = truth_model(1.0);
  return c;
}

std::vector<PlannedPose> ferraris_plan() {
  const char* names[6] = {"x_up", "x_down", "y_up", "y_down", "z_up", "z_down"};
  std::vector<PlannedPose> plan;
  for (int i = 0; i < 6; ++i) plan.push_back({names[i], kUps[i]});
  return plan;
}

AccelCalibration planned_fit(const ImuLog& log, const AccelCalibrationOptions& o, const StaticDetectionOptions& d,
                             Eigen::Vector3d* delta, std::vector<std::string>* problems = nullptr) {
  const StaticDetection det = detect_static(log, 8.0, d);
  const PlannedMatch m = match_plan(det.intervals, ferraris_plan(), o);
  if (problems) *problems = m.problems;
  std::vector<StaticInterval> used;
  std::vector<Eigen::Vector3d> ups;
  for (std::size_t i = 0; i < det.intervals.size(); ++i) {
    if (m.pose_of_interval[i] >= 6) continue;
    used.push_back(det.intervals[i]);
    ups.push_back(kUps[m.pose_of_interval[i]]);
  }
  return calibrate_accel_planned(used, ups, o, delta);
}

TEST(AccelPlanned, SixFerrarisPosesGiveTheTruthAndTheFixtureRotation) {
  for (const Eigen::Vector3d& delta_true : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.004, -0.007, 0.009)}) {
    const Simulation sim = simulate(six_pose_session(delta_true));
    AccelCalibrationOptions o;
    o.g_mps2 = sim.truth.reference.g_mps2;
    Eigen::Vector3d delta;
    std::vector<std::string> problems;
    const AccelCalibration cal = planned_fit(sim.log, o, {}, &delta, &problems);
    ASSERT_TRUE(cal.status.usable()) << cal.status.message;
    EXPECT_TRUE(problems.empty());
    const auto est = params(cal.model), truth = params(truth_model(1.0));
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(est[i], truth[i], 1e-9) << accel_parameter_name(i);
    EXPECT_LT((delta - delta_true).norm(), 1e-9);  // the fixture's rotation against the triad, rad
  }
}

TEST(AccelPlanned, MissingPoseIsReported) {
  const Simulation sim = simulate(six_pose_session(Eigen::Vector3d::Zero()));
  ImuLog cut = slice_relative(sim.log, 0.0, 40.0);  // the z poses are beyond 40 s
  AccelCalibrationOptions o;
  o.g_mps2 = sim.truth.reference.g_mps2;
  Eigen::Vector3d delta;
  std::vector<std::string> problems;
  planned_fit(cut, o, {}, &delta, &problems);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.back().find("z_down"), std::string::npos) << problems.back();
}

TEST(AccelPlannedRealData, ImucalFerrarisSessionCalibratesWithItsPlan) {
  INSWB_SHARED_DATA_OR_SKIP(file, "calib/imucal/annotated_session.csv");
  const ReadOptions r = imucal_read_options();
  AccelCalibrationOptions o;
  o.sensitivity = 2048.0 / units::kStandardGravity;                  // 2048 LSB/g (data README)
  o.g_mps2 = site_reference({deg_to_rad(49.6), 0.0, 300.0}).g_mps2;  // Erlangen, the data's lab
  StaticDetectionOptions d;
  d.min_duration_s = 1.0;
  Eigen::Vector3d delta;
  std::vector<std::string> problems;
  const AccelCalibration cal = planned_fit(read_imu_log(file, r), o, d, &delta, &problems);
  ASSERT_TRUE(cal.status.usable()) << cal.status.message;
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_LT(cal.model.scale_factor.cwiseAbs().maxCoeff(), 0.05);  // MEMS: within a few percent of 2048 LSB/g
  EXPECT_LT(cal.model.bias.cwiseAbs().maxCoeff(), 0.1 * 2048.0);  // under 100 mg
  EXPECT_LT(units::rad_to_deg(delta.norm()), 10.0);               // a hand-held cube, not askew by much
  EXPECT_LT(cal.residual_rms_mps2, 0.2 * cal.residual_rms_before_mps2);
  RecordProperty("imucal",
                 "sf " + std::to_string(cal.model.scale_factor.x()) + " " + std::to_string(cal.model.scale_factor.y()) +
                     " " + std::to_string(cal.model.scale_factor.z()) + " bias " + std::to_string(cal.model.bias.x()) +
                     " " + std::to_string(cal.model.bias.y()) + " " + std::to_string(cal.model.bias.z()) + " rms " +
                     std::to_string(cal.residual_rms_before_mps2) + " -> " + std::to_string(cal.residual_rms_mps2) +
                     " delta_deg " + std::to_string(units::rad_to_deg(delta.norm())));
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

// The stage (accel_stage.hpp) on raw counts: the profile's nominal (sensitivity and offset in
// sensor axes, mapped to body axes), else the sphere through the poses; both within the same
// physics-derived tolerances as the direct fit above.
TEST(AccelStage, RawCountsTakeTheProfilesNominalElseOneFromThePoses) {
  SimulationConfig c = session(0.0, 2);
  const double N = 2048.0 / units::kStandardGravity;
  c.errors.accel = truth_model(N);
  c.errors.accel.bias += Eigen::Vector3d(30, -12, 7);
  c.accel_output = Signal::kCounts;
  const Simulation sim = simulate(c);
  const SiteReference site = site_reference(c.site);
  DeviceProfile p;
  p.accel.output = Signal::kCounts;
  p.accel.sensitivity = N;
  const AccelStageResult with = calibrate_accel(sim.log, site, &p, {});
  ASSERT_TRUE(with.status().usable()) << with.status().message;
  EXPECT_EQ(with.nominal_source, "profile");
  EXPECT_DOUBLE_EQ(with.fit.g_mps2, site.g_mps2);
  EXPECT_NEAR(with.session.calibration.model.scale_factor.x(), 800e-6, 20e-6);
  EXPECT_NEAR(with.session.calibration.model.bias.x(), c.errors.accel.bias.x(), 0.5);
  const AccelStageResult without = calibrate_accel(sim.log, site, nullptr, {});
  ASSERT_TRUE(without.status().usable()) << without.status().message;
  EXPECT_NE(without.nominal_source.find("from the data"), std::string::npos);
  ASSERT_EQ(without.notes.size(), 1u);
  // N (1 + S) is what the poses determine, whichever nominal it is split against.
  const double ns_with = with.fit.sensitivity * (1.0 + with.session.calibration.model.scale_factor.x());
  const double ns_without = without.fit.sensitivity * (1.0 + without.session.calibration.model.scale_factor.x());
  EXPECT_NEAR(ns_without / ns_with, 1.0, 20e-6);
}

TEST(AccelStage, OptionsValidateThemselvesAndALogWithoutAccelerometersIsNamed) {
  AccelStageOptions o;
  EXPECT_FALSE(validate(o));
  o.detection.threshold_factor = 0.5;
  ASSERT_TRUE(validate(o));
  EXPECT_EQ(validate(o)->option, "threshold_factor");
  o.detection.threshold_factor.reset();
  o.detection.min_duration_s = -1.0;
  EXPECT_EQ(validate(o)->option, "min_duration_s");
  ImuLog gyro_only;
  gyro_only.source = "g.csv";
  gyro_only.t_ns = {0, 1, 2};
  for (int i = 0; i < 3; ++i) gyro_only.channel[i] = {0.0, 0.0, 0.0};
  EXPECT_THROW(calibrate_accel(gyro_only, site_reference({0.4, 0.0, 0.0}), nullptr, {}), InputError);
}

}  // namespace
}  // namespace inswb::calib
