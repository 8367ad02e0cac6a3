// The alignment stage as one call (static_alignment.hpp): calibrations applied before anything
// else, the heading refused where it cannot be observed, the options checked, a reference
// evaluated. Simulated logs of known truth; tolerances from notes/alignment-limits.md.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/align/static_alignment.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"

namespace inswb::align {
namespace {

using testsupport::ScenarioBuilder;
using units::deg_to_rad;

const Geodetic kSite{deg_to_rad(23.0), deg_to_rad(120.2), 50.0};

SimulationConfig tactical(double yaw_deg, const Eigen::Vector3d& gyro_bias) {
  return ScenarioBuilder()
      .at_rate_hz(100.0)
      .static_for_s(300.0)
      .at_site(kSite)
      .attitude({0.01, -0.02, deg_to_rad(yaw_deg)})
      .gyro_arw_deg_rth(0.007)
      .accel_vrw_mps_rth(0.0288)
      .gyro_bias(gyro_bias)
      .config();
}

NoiseDescription spec_sheet(double gyro_repeat_deg_h) {
  NoiseDescription d;
  d.profile = DeviceProfile{};
  d.profile->spec.gyro_arw = units::deg_rth_to_rad_s_rthz(0.007);
  d.profile->spec.accel_vrw = units::mps_rth_to_mps2_rthz(0.0288);
  d.profile->spec.gyro_bias_repeatability = units::deg_h_to_rad_s(gyro_repeat_deg_h);
  d.profile->spec.accel_bias_repeatability = units::ug_to_mps2(50.0);
  return d;
}

AlignmentOptions fast() {
  AlignmentOptions o;
  o.taps = 201;
  return o;
}

TEST(StaticAlignmentStage, TheCalibrationIsAppliedBeforeTheAlignment) {
  // A 20 deg/h gyro bias east turns the heading by ε/(Ω cos L) ≈ 20/15/0.92 rad: far off. The
  // calibration that names it removes it; the heading then lies within its own 3σ of the truth.
  const Eigen::Vector3d bias = Eigen::Vector3d(0.0, 1.0, 0.3) * units::deg_h_to_rad_s(20.0);
  const Simulation sim = simulate(tactical(40.0, bias));
  StaticAlignmentInputs in;
  in.noise = spec_sheet(0.05);
  TriadCalibration cal;
  cal.triad = Triad::kGyro;
  cal.model.bias = bias;
  cal.bias_sigma = Eigen::Vector3d::Constant(units::deg_h_to_rad_s(0.05));
  in.noise.calibrations = {cal};
  const StaticAlignment a = align_static(sim.log, site_reference(kSite), in, fast());
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_EQ(a.model.gyro_bias_source, "calibration sigma and bias instability");
  const double yaw_err = wrap_pi(a.result.fine.euler_nb.yaw_rad - deg_to_rad(40.0));
  EXPECT_LT(std::abs(yaw_err), 3.0 * a.result.fine.euler_sigma_rad.z()) << yaw_err;
  EXPECT_EQ(a.final_prediction.time_s.size(), 1u);
  EXPECT_EQ(a.coarse_prediction.time_s.size(), a.result.coarse.history.size());
}

TEST(StaticAlignmentStage, AnUnobservableHeadingStillLevelsAndIsGivenOnlyWhenForced) {
  const Simulation sim = simulate(tactical(40.0, Eigen::Vector3d::Zero()));
  StaticAlignmentInputs in;
  in.noise = spec_sheet(1000.0);  // a 1000 deg/h turn-on bias: no north from these gyros
  const StaticAlignment levelled = align_static(sim.log, site_reference(kSite), in, fast());
  ASSERT_TRUE(levelled.ok()) << levelled.message;
  EXPECT_EQ(levelled.status, AlignmentStatus::kLevelled);
  EXPECT_NE(levelled.message.find("heading is not observable"), std::string::npos);
  EXPECT_FALSE(levelled.heading_observable);
  EXPECT_FALSE(levelled.heading_forced);
  // The level is still good: ∇/g with a 50 µg repeatability is 10 arcsec.
  EXPECT_LT(std::abs(levelled.result.fine.euler_nb.roll_rad - 0.01), 5.0 * units::arcsec_to_rad(10.3) + 1e-4);
  in.force_heading = true;
  const StaticAlignment forced = align_static(sim.log, site_reference(kSite), in, fast());
  ASSERT_TRUE(forced.ok());
  EXPECT_FALSE(forced.heading_observable);
  EXPECT_TRUE(forced.heading_forced);
  // Its σ is the true, large one. The mean rate knows the bias better than a 1000 deg/h prior: to
  // within the Earth rate Ω, which the unknown heading cannot place, and the Earth rate is then
  // compensated about an unknown horizontal axis (Ω cos L more), so the floor is about
  // √(Ω² + (Ω cos L)²)/(Ω cos L) = √(1 + cos² 23°)/cos 23° = 1.48 rad (85°): not the prior's 72 rad
  // nor a small angle.
  EXPECT_TRUE(forced.result.gyro_bias_start.used);
  EXPECT_NEAR(forced.sigma_rad.z(), forced.final_prediction.heading_bias_floor_rad, 1e-12);
  const double cos_L = std::cos(kSite.lat_rad);
  EXPECT_NEAR(forced.sigma_rad.z(), std::sqrt(1.0 + cos_L * cos_L) / cos_L, 0.02);
}

TEST(StaticAlignmentStage, InputsThatDoNotFitAreInputErrorsAndShortLogsInsufficientData) {
  const Simulation sim = simulate(tactical(40.0, Eigen::Vector3d::Zero()));
  StaticAlignmentInputs in;
  in.noise = spec_sheet(0.05);
  ImuLog counts = sim.log;
  counts.gyro_signal = Signal::kCounts;  // and a profile whose gyros are not counts
  EXPECT_THROW(align_static(counts, site_reference(kSite), in, fast()), InputError);
  ImuLog no_accel = sim.log;
  for (int i = 3; i < 6; ++i) no_accel.channel[i].clear();
  EXPECT_THROW(align_static(no_accel, site_reference(kSite), in, fast()), InputError);
  in.reference = ReferenceAttitude{{1e6, 1e6 + 1.0}, {{0, 0, 0}, {0, 0, 0}}, "ref.csv"};  // long after the log
  EXPECT_THROW(align_static(sim.log, site_reference(kSite), in, fast()), InputError);
  in.reference.reset();
  SimulationConfig short_cfg = tactical(40.0, Eigen::Vector3d::Zero());
  short_cfg.duration_s = 12.0;
  EXPECT_THROW(align_static(simulate(short_cfg).log, site_reference(kSite), in, fast()), InsufficientDataError);
}

TEST(StaticAlignmentStage, OptionsValidateThemselves) {
  EXPECT_FALSE(validate(AlignmentOptions{}));
  AlignmentOptions o;
  o.taps = 200;
  EXPECT_EQ(validate(o)->option, "taps");
  o = {};
  o.coarse.window_s = 0.0;
  EXPECT_EQ(validate(o)->option, "coarse.window_s");
  o = {};
  o.fine.update_rate_hz = 1000.0;
  EXPECT_EQ(validate(o)->option, "fine.update_rate_hz");
  o = {};
  o.cutoff_hz = std::nan("");
  EXPECT_EQ(validate(o)->option, "cutoff_hz");
}

}  // namespace
}  // namespace inswb::align

#include <inswb/calib/repeatability.hpp>
#include <inswb/devices/det_math.hpp>

namespace inswb::align {
namespace {

// A unit whose gyro bias turns on 0.7 deg/h apart from session to session (flicker only
// 0.05 deg/h): the 2.5 B rule knows nothing of it and is far too confident; the prior from eight
// earlier sessions' calibrations (the unit's history) makes the heading σ honest. 16 alignments,
// each corrected by the last calibration: the RMS of the normalized heading errors lies below
// 1.46 with 99 % probability when σ is not too small (χ²₁₆). The prior takes the upper 68 % bound
// of R (eight sessions: about 1.36 × the estimate), so the RMS is expected near 1/1.36 = 0.74 and
// lies above 0.45 unless the prior is needlessly wide.
TEST(StaticAlignmentStage, TheUnitsMeasuredTurnOnRepeatabilityMakesTheHeadingSigmaHonest) {
  const double tau = units::deg_h_to_rad_s(0.7), cal_sigma = units::deg_h_to_rad_s(0.03);
  const Eigen::Vector3d b_err = Eigen::Vector3d(0.8, -0.5, 0.3) * units::deg_h_to_rad_s(1.0);
  SimulationConfig unit = tactical(0.0, b_err);
  unit.rate_hz = 100.0;
  unit.gyro_noise.bias_instability = units::deg_h_to_rad_s(0.05);
  unit.accel_noise.bias_instability = units::ug_to_mps2(5.0);
  unit.gyro_noise.turn_on = tau;
  const auto turn_on = [&](std::uint64_t seed) {
    SimulationConfig c = unit;
    c.seed = seed;
    c.duration_s = 0.05;
    return simulate(c).truth.turn_on_gyro;
  };
  // The history: eight calibrations, each the bias of its session within the calibration's σ.
  det::Rng cal_rng(99);
  std::array<std::vector<double>, 3> values;
  Eigen::Vector3d last_cal = Eigen::Vector3d::Zero();
  for (std::uint64_t k = 0; k < 8; ++k) {
    const Eigen::Vector3d t = turn_on(7000 + k);
    for (int a = 0; a < 3; ++a) {
      last_cal[a] = b_err[a] + t[a] + cal_sigma * cal_rng.gaussian();
      values[a].push_back(last_cal[a]);
    }
  }
  UnitRepeatability history;
  double r2 = 0.0, hi2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const calib::Repeatability r = calib::repeatability(values[a], std::vector<double>(8, cal_sigma));
    r2 += r.value * r.value / 3.0;
    hi2 += r.hi * r.hi / 3.0;
  }
  history.gyro_bias = std::sqrt(r2);
  history.gyro_bias_hi = std::sqrt(hi2);
  history.gyro_sessions = 8;
  TriadCalibration cal;
  cal.triad = Triad::kGyro;
  cal.model.bias = last_cal;
  cal.bias_sigma = Eigen::Vector3d::Constant(cal_sigma);
  cal.scale_factor_sigma = Eigen::Vector3d::Constant(20e-6);
  TriadCalibration accel;
  accel.triad = Triad::kAccel;
  accel.bias_sigma = Eigen::Vector3d::Constant(units::ug_to_mps2(10.0));

  double z2_history = 0.0, z2_rule = 0.0;
  const int runs = 16;
  int rule_rejected = 0;
  for (int i = 0; i < runs; ++i) {
    det::Rng yaw_rng(600 + static_cast<std::uint64_t>(i));
    const double yaw = units::deg_to_rad(360.0 * yaw_rng.uniform());
    SimulationConfig c = unit;
    c.motion.C_b_n0 = C_b_n_from_euler({0.01, -0.02, yaw});
    c.seed = 8000 + static_cast<std::uint64_t>(i);
    const ImuLog log = simulate(c).log;
    StaticAlignmentInputs in;
    in.noise = spec_sheet(0.0);
    in.noise.profile->spec.gyro_bias_instability = unit.gyro_noise.bias_instability;
    in.noise.profile->spec.accel_bias_instability = unit.accel_noise.bias_instability;
    in.noise.calibrations = {cal, accel};
    const StaticAlignment rule = align_static(log, site_reference(kSite), in, fast());
    in.noise.history = history;
    const StaticAlignment known = align_static(log, site_reference(kSite), in, fast());
    ASSERT_TRUE(known.ok()) << known.message;
    EXPECT_NE(known.model.gyro_bias_source.find("history"), std::string::npos);
    const double err = wrap_pi(known.result.fine.euler_nb.yaw_rad - yaw);
    z2_history += std::pow(err / known.result.fine.euler_sigma_rad.z(), 2);
    // The blanket rule's prior is violated by this unit's turn-on scatter: the fine stage's
    // consistency test rejects some runs outright (a gyro bias many σ beyond its prior); the
    // rest show it as errors beyond their σ.
    if (!rule.ok()) {
      EXPECT_NE(rule.message.find("gyro bias"), std::string::npos) << rule.message;
      ++rule_rejected;
      continue;
    }
    z2_rule += std::pow(wrap_pi(rule.result.fine.euler_nb.yaw_rad - yaw) / rule.result.fine.euler_sigma_rad.z(), 2);
  }
  const double z_history = std::sqrt(z2_history / runs);
  const double z_rule = rule_rejected < runs ? std::sqrt(z2_rule / (runs - rule_rejected)) : INFINITY;
  RecordProperty("z_rms_yaw_history", std::to_string(z_history));
  RecordProperty("z_rms_yaw_rule", std::to_string(z_rule));
  EXPECT_GT(z_history, 0.45);
  EXPECT_LT(z_history, 1.46);
  RecordProperty("rule_rejected", std::to_string(rule_rejected));
  EXPECT_TRUE(z_rule > 2.0 || rule_rejected >= runs / 4)
      << "the blanket rule must be visibly too confident for this unit, or the test shows nothing: z " << z_rule
      << ", rejected " << rule_rejected;
}

}  // namespace
}  // namespace inswb::align

#include <vector>

namespace inswb::align {
namespace {

// Every field of a configuration, in a fixed order (the builder's tests compare them all).
std::vector<double> fields_of(const SimulationConfig& c) {
  std::vector<double> f = {double(c.seed), c.rate_hz, double(c.t0_ns), c.duration_s};
  f.insert(f.end(), {c.site.lat_rad, c.site.lon_rad, c.site.h_m});
  f.insert(f.end(), {double(static_cast<int>(c.gyro_output)), double(static_cast<int>(c.accel_output))});
  f.insert(f.end(), {c.outliers.probability, c.outliers.gyro_amplitude, c.outliers.accel_amplitude});
  f.push_back(c.vibration.fundamental_hz);
  const auto add = [&f](const auto& m) { f.insert(f.end(), m.data(), m.data() + m.size()); };
  add(c.motion.C_b_n0);
  for (const MotionSegment& s : c.motion.segments) {
    f.insert(f.end(), {double(static_cast<int>(s.kind)), s.duration_s, s.angle_rad, s.rate_rad_s, s.accel_rad_s2});
    add(s.axis_n);
  }
  for (const TriadModel* t : {&c.errors.gyro, &c.errors.accel}) {
    add(t->bias);
    add(t->scale_factor);
    add(t->misalignment);
    f.push_back(t->sensitivity);
  }
  for (const TriadNoise* n : {&c.gyro_noise, &c.accel_noise})
    f.insert(f.end(), {n->white, n->bias_instability, n->flicker_tau_min_s, n->flicker_tau_max_s, n->random_walk,
                       n->quantization, n->turn_on});
  add(c.vibration.harmonics);
  add(c.vibration.gyro_amplitude);
  add(c.vibration.accel_amplitude);
  return f;
}

// The tests' configurations come from the builder (tests/support/scenario_builder.hpp) on the
// promise that it builds what the hand-written fields did: each call sets its own field, converted
// as the units:: function converts it, and leaves every other at SimulationConfig's default.
TEST(ScenarioBuilder, EachCallSetsTheFieldItNamesAndLeavesTheRestAtTheirDefaults) {
  EXPECT_EQ(fields_of(ScenarioBuilder().config()), fields_of(SimulationConfig{}));

  ImuCalibration errors;
  errors.gyro.scale_factor = Eigen::Vector3d(1e-4, -2e-4, 3e-4);
  errors.accel.misalignment(2, 1) = 5e-5;
  SimulationConfig hand;
  hand.seed = 7;
  hand.rate_hz = 400.0;
  hand.duration_s = 600.0;
  hand.site = {deg_to_rad(-35.0), deg_to_rad(11.0), 300.0};
  hand.motion.C_b_n0 = C_b_n_from_euler({deg_to_rad(1.5), deg_to_rad(-0.8), deg_to_rad(75.0)});
  hand.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.007);
  hand.accel_noise.white = units::mps_rth_to_mps2_rthz(0.0288);
  hand.gyro_noise.bias_instability = units::deg_h_to_rad_s(0.05);
  hand.accel_noise.bias_instability = units::ug_to_mps2(5.0);
  hand.gyro_noise.random_walk = 1e-6;
  hand.errors = errors;
  hand.errors.gyro.bias = Eigen::Vector3d(1e-5, -2e-5, 3e-5);
  hand.errors.accel.bias = Eigen::Vector3d(1e-3, 2e-3, -3e-3);
  hand.gyro_output = hand.accel_output = Signal::kIncrement;
  const SimulationConfig built = ScenarioBuilder()
                                     .seed(7)
                                     .at_rate_hz(400.0)
                                     .static_for_s(600.0)
                                     .at_site_deg(-35.0, 11.0, 300.0)
                                     .attitude_deg(1.5, -0.8, 75.0)
                                     .gyro_arw_deg_rth(0.007)
                                     .accel_vrw_mps_rth(0.0288)
                                     .gyro_bias_instability(units::deg_h_to_rad_s(0.05))
                                     .accel_bias_instability(units::ug_to_mps2(5.0))
                                     .gyro_random_walk(1e-6)
                                     .errors(errors)
                                     .gyro_bias(Eigen::Vector3d(1e-5, -2e-5, 3e-5))
                                     .accel_bias(Eigen::Vector3d(1e-3, 2e-3, -3e-3))
                                     .increments()
                                     .config();
  EXPECT_EQ(fields_of(built), fields_of(hand));

  // The SI calls and a motion (whose length 0 is the motion's own).
  Motion turn;
  turn.C_b_n0 = C_b_n_from_euler({0.1, -0.2, 0.3});
  turn.segments = {MotionSegment{MotionSegment::Kind::kRotate, 0.0, Eigen::Vector3d::UnitX(), 1.0, 0.5, 2.0}};
  SimulationConfig moving;
  moving.site = kSite;
  moving.motion = turn;
  moving.gyro_noise.white = 2e-4;
  moving.accel_noise.white = 5e-4;
  moving.errors.accel = errors.accel;
  const SimulationConfig built_moving = ScenarioBuilder()
                                            .at_site(kSite)
                                            .moving(turn)
                                            .gyro_white(2e-4)
                                            .accel_white(5e-4)
                                            .accel_errors(errors.accel)
                                            .config();
  EXPECT_EQ(fields_of(built_moving), fields_of(moving));
  // A log at rest drops the motion's segments and keeps its attitude.
  const SimulationConfig at_rest = ScenarioBuilder().moving(turn).static_for_s(5.0).config();
  EXPECT_TRUE(at_rest.motion.segments.empty());
  EXPECT_EQ(at_rest.motion.C_b_n0, turn.C_b_n0);
}

}  // namespace
}  // namespace inswb::align
