// inspect on simulated logs of known truth: each unit mix-up is injected and must be named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <inswb/devices/frames.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {
namespace {

using ::testing::HasSubstr;
using units::deg_to_rad;

DeviceProfile imu500() {  // paper Table 1, as devices/profiles/imu500.yaml
  DeviceProfile p;
  p.name = "IMU500";
  p.grade = Grade::kTactical;
  p.rate_hz = 600;
  p.spec.gyro_arw = units::deg_rth_to_rad_s_rthz(0.007);
  p.spec.gyro_bias_instability = units::deg_h_to_rad_s(0.3);
  p.spec.accel_vrw = units::mps_rth_to_mps2_rthz(0.0288);
  p.spec.accel_bias_instability = units::ug_to_mps2(20);
  p.gyro.range = deg_to_rad(400);
  p.accel.range = 10 * units::kStandardGravity;
  return p;
}

Simulation static_imu500(double duration_s = 60.0) {
  SimulationConfig c;
  c.rate_hz = 600;
  c.site = {deg_to_rad(23.0), deg_to_rad(120.2), 30.0};
  c.motion.C_b_n0 = C_b_n_from_euler({deg_to_rad(2), deg_to_rad(-1), deg_to_rad(75)});
  c.duration_s = duration_s;
  c.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.007);
  c.accel_noise.white = units::mps_rth_to_mps2_rthz(0.0288);
  c.errors.gyro.bias = Eigen::Vector3d(1, -2, 0.5) * units::deg_h_to_rad_s(1.0);
  c.seed = 5;
  return simulate(c);
}

InspectOptions options_for(const Simulation& sim, bool with_profile = true) {
  InspectOptions o;
  o.site = sim.log.site;
  if (with_profile) o.profile = imu500();
  return o;
}

const Finding& finding(const InspectReport& r, const std::string& check) {
  for (const auto& f : r.findings) {
    if (f.check == check) return f;
  }
  static const Finding none{"", Verdict::kSkipped, "no such finding"};
  return none;
}

void scale(ImuLog& log, int first, double factor) {
  for (int c = first; c < first + 3; ++c) {
    for (double& v : log.channel[c]) v *= factor;
  }
}

TEST(Inspect, CleanTacticalLogPassesEveryCheck) {
  const Simulation sim = static_imu500();
  const InspectReport r = inspect(sim.log, {}, options_for(sim));
  EXPECT_NEAR(r.rate_hz, 600.0, 1e-6);
  EXPECT_NEAR(r.duration_s, 60.0, 1e-9);
  EXPECT_FALSE(r.has_failures());
  for (const auto& f : r.findings) EXPECT_EQ(f.verdict, Verdict::kPass) << f.check << ": " << f.message;
  EXPECT_NEAR(r.rest.f_mps2 / r.rest.g_mps2, 1.0, 1e-4);
  // |ω| at rest: Earth rate plus the injected bias, within the ARW of a 60 s mean.
  const Eigen::Vector3d w_true =
      static_omega_ib_b(sim.log.site ? C_b_n_from_euler({deg_to_rad(2), deg_to_rad(-1), deg_to_rad(75)})
                                     : Eigen::Matrix3d::Identity(),
                        sim.truth.reference) +
      Eigen::Vector3d(1, -2, 0.5) * units::deg_h_to_rad_s(1.0);
  EXPECT_NEAR(r.rest.omega_rad_s, w_true.norm(), 5 * units::deg_rth_to_rad_s_rthz(0.007) / std::sqrt(59.0));
  EXPECT_DOUBLE_EQ(r.static_fraction, 1.0);
}

TEST(Inspect, NamesEachGyroUnitMixUp) {
  const Simulation sim = static_imu500();
  ImuLog log = sim.log;
  scale(log, 0, units::kRadToDeg);  // a deg/s file read as rad/s
  EXPECT_THAT(finding(inspect(log, {}, options_for(sim)), "gyro_units").message, HasSubstr("deg/s read as rad/s"));
  log = sim.log;
  scale(log, 0, units::kDegToRad);  // a rad/s file read as deg/s: only a gyro that sees Earth rate can tell
  const Finding f = finding(inspect(log, {}, options_for(sim)), "gyro_units");
  EXPECT_EQ(f.verdict, Verdict::kFail);
  EXPECT_THAT(f.message, HasSubstr("rad/s read as deg/s"));
  log = sim.log;
  scale(log, 0, 1.0 / 600.0);  // per-sample increments read as rates
  EXPECT_THAT(finding(inspect(log, {}, options_for(sim)), "gyro_units").message, HasSubstr("increments read as rates"));
  log = sim.log;
  scale(log, 0, units::rad_s_to_deg_h(1.0));  // deg/h read as rad/s
  EXPECT_THAT(finding(inspect(log, {}, options_for(sim)), "gyro_units").message, HasSubstr("deg/h read as rad/s"));
}

TEST(Inspect, NamesEachAccelUnitMixUp) {
  const Simulation sim = static_imu500();
  ImuLog log = sim.log;
  scale(log, 3, 1.0 / units::kStandardGravity);  // a file in g read as m/s²
  EXPECT_THAT(finding(inspect(log, {}, options_for(sim)), "accel_units").message, HasSubstr("g read as m/s^2"));
  log = sim.log;
  scale(log, 3, 1000.0 / units::kStandardGravity);
  EXPECT_THAT(finding(inspect(log, {}, options_for(sim)), "accel_units").message, HasSubstr("mg read as m/s^2"));
  log = sim.log;
  for (int c = 3; c < 6; ++c)
    for (double& v : log.channel[c]) v = std::round(v / units::kStandardGravity * 4096.0);  // 12-bit counts
  EXPECT_THAT(finding(inspect(log, {}, options_for(sim)), "accel_units").message, HasSubstr("raw counts read as SI"));
}

TEST(Inspect, CountsThroughTheProfileScale) {
  const Simulation sim = static_imu500();
  ImuLog log = sim.log;
  DeviceProfile p = imu500();
  p.accel.output = Signal::kCounts;
  p.accel.sensitivity = 2048.0 / units::kStandardGravity;
  p.accel.offset_counts = Eigen::Vector3d(100, -50, 30);
  for (int a = 0; a < 3; ++a)
    for (double& v : log.channel[3 + a]) v = std::round(v * p.accel.sensitivity + p.accel.offset_counts[a]);
  log.accel_signal = Signal::kCounts;
  InspectOptions o = options_for(sim);
  o.profile = p;
  const InspectReport r = inspect(log, {}, o);
  EXPECT_EQ(finding(r, "accel_units").verdict, Verdict::kPass) << finding(r, "accel_units").message;
  EXPECT_NEAR(r.rest.f_mps2 / r.rest.g_mps2, 1.0, 1e-3);  // 1 count in 2048
  o.profile.reset();
  EXPECT_EQ(finding(inspect(log, {}, o), "accel_units").verdict, Verdict::kSkipped);
}

TEST(Inspect, GapsAnomaliesAndSaturation) {
  const Simulation sim = static_imu500(10.0);
  ImuLog log = sim.log;
  const std::size_t cut = 3000;
  for (auto* v : {&log.t_ns}) v->erase(v->begin() + cut, v->begin() + cut + 50);
  for (auto& ch : log.channel) ch.erase(ch.begin() + cut, ch.begin() + cut + 50);
  for (std::size_t k = 100; k < 110; ++k) log[Channel::kGz][k] = deg_to_rad(400.0);  // at full scale
  std::vector<LogAnomaly> anomalies = {{LogAnomaly::Kind::kNonFinite, 5, 7, 3, 0, 0},
                                       {LogAnomaly::Kind::kTimeDuplicated, 9, 11, 1, 0, 0}};
  const InspectReport r = inspect(log, anomalies, options_for(sim));
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_NEAR(r.gaps[0].length_s, 51.0 / 600.0, 1e-8);
  EXPECT_NEAR(r.gaps[0].t_s, static_cast<double>(cut) / 600.0 - 1.0 / 600.0, 1e-8);
  EXPECT_EQ(finding(r, "gaps").verdict, Verdict::kWarn);
  EXPECT_EQ(finding(r, "non_finite").verdict, Verdict::kFail);
  EXPECT_THAT(finding(r, "non_finite").message, HasSubstr("line 7"));
  EXPECT_EQ(finding(r, "time").verdict, Verdict::kFail);
  EXPECT_EQ(r.channels[2].saturated, 10u);
  EXPECT_EQ(finding(r, "saturation").verdict, Verdict::kWarn);
  EXPECT_EQ(r.histogram.above, 1u);
}

TEST(Inspect, StaticAndMovingStretchesFollowTheMotion) {
  // Three 20 s poses with two 90° rotations at 30°/s between them: 60 of 66 s at rest.
  SimulationConfig c;
  c.rate_hz = 200;
  c.site = {deg_to_rad(48.0), 0.0, 0.0};
  c.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.2);
  c.accel_noise.white = units::mps_rth_to_mps2_rthz(0.2);
  MotionSegment hold, rot;
  hold.duration_s = 20.0;
  rot.kind = MotionSegment::Kind::kRotate;
  rot.axis_n = Eigen::Vector3d::UnitX();
  rot.angle_rad = deg_to_rad(90);
  rot.rate_rad_s = deg_to_rad(30);
  c.motion.segments = {hold, rot, hold, rot, hold};
  const Simulation sim = simulate(c);
  InspectOptions o;
  o.site = c.site;
  const InspectReport r = inspect(sim.log, {}, o);
  std::size_t moving = 0;
  for (const auto& s : r.stretches) moving += s.moving;
  EXPECT_EQ(moving, 2u);
  // Each rotation lasts 3 s; 1 s windows straddling its ends count as moving: at most 2 more.
  EXPECT_NEAR(r.static_fraction * r.duration_s, 60.0, 4.0);
  EXPECT_EQ(finding(r, "accel_units").verdict, Verdict::kPass);
}

TEST(Inspect, ConstantRatePlateauIsMotion) {
  SimulationConfig c;
  c.rate_hz = 100;
  MotionSegment hold, spin;
  hold.duration_s = 10;
  spin.kind = MotionSegment::Kind::kSpin;
  spin.rate_rad_s = deg_to_rad(10);
  spin.duration_s = 10;
  c.motion.segments = {hold, spin, hold};
  c.gyro_noise.white = 1e-4;
  const InspectReport r = inspect(simulate(c).log, {}, {});
  ASSERT_EQ(r.stretches.size(), 3u);
  EXPECT_TRUE(r.stretches[1].moving);
  EXPECT_NEAR(r.stretches[1].t_end_s - r.stretches[1].t_begin_s, 10.0, 2.0);
}

}  // namespace
}  // namespace inswb
