// Every grade, every rate (DESIGN "Quality bars"): the alignment stage as a new user runs it (a
// grade, no calibration, no noise file: the white noise from the log itself) on static logs of
// consumer, industrial, tactical and navigation grade at 1, 10, 100, 400 and 2000 Hz. In every cell:
// no divergence and no refusal where levelling exists; roll and pitch within their σ over seeds;
// the heading given only where the feasibility finds it, then within its σ and never below its
// floor. Turn-on biases are drawn from the grade's own table (inswb/devices/grade.hpp), and the
// consumer cells add the datasheet extremes (MPU-6050: ±20 °/s, ±80 mg).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <inswb/align/static_alignment.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/grade.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <random>
#include <vector>

namespace inswb::align {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

struct GradeNoise {
  Grade grade;
  double arw_deg_rth, vrw_mps_rth, gyro_bi_deg_h, accel_bi_ug;
};
// White noise and bias instability typical of each grade (notes/alignment-limits.md's rows:
// ICM-20602-class consumer, ADIS16465-class industrial, HG1700/IMU500-class tactical, HG9900-class
// navigation).
const GradeNoise kGradeNoise[] = {
    {Grade::kConsumer, 0.3, 0.2, 20.0, 100.0},
    {Grade::kIndustrial, 0.15, 0.1, 3.0, 30.0},
    {Grade::kTactical, 0.05, 0.03, 0.5, 20.0},
    {Grade::kNavigation, 0.002, 0.002, 0.005, 5.0},
};
const double kRates[] = {1.0, 10.0, 100.0, 400.0, 2000.0};

// Long enough for the coarse rule's two windows and the fine stage at every rate, short enough to
// keep the 2 kHz cells fast.
double duration_for(double rate_hz) {
  return rate_hz <= 10.0 ? 600.0 : rate_hz <= 100.0 ? 300.0 : rate_hz <= 400.0 ? 120.0 : 60.0;
}

struct Case {
  SimulationConfig config;
  EulerZyx truth;
};

Case make_case(const GradeNoise& g, double rate_hz, unsigned seed, double lat_deg) {
  std::mt19937_64 rng(seed * 7919u + static_cast<unsigned>(rate_hz) + 31u * static_cast<unsigned>(g.grade));
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const GradeFigures& f = grade_figures(g.grade);
  Case c;
  c.truth = {deg_to_rad(3.0 * u(rng)), deg_to_rad(3.0 * u(rng)), deg_to_rad(180.0 * u(rng))};
  SimulationConfig& s = c.config;
  s.seed = seed + 1000u * static_cast<unsigned>(g.grade) + static_cast<unsigned>(rate_hz);
  s.rate_hz = rate_hz;
  s.duration_s = duration_for(rate_hz);
  s.site = {deg_to_rad(lat_deg), deg_to_rad(11.0), 300.0};
  s.motion.C_b_n0 = C_b_n_from_euler(c.truth);
  s.gyro_noise.white = units::deg_rth_to_rad_s_rthz(g.arw_deg_rth);
  s.accel_noise.white = units::mps_rth_to_mps2_rthz(g.vrw_mps_rth);
  s.gyro_noise.bias_instability = units::deg_h_to_rad_s(g.gyro_bi_deg_h);
  s.accel_noise.bias_instability = units::ug_to_mps2(g.accel_bi_ug);
  for (int a = 0; a < 3; ++a) {
    s.errors.gyro.bias[a] = f.gyro_bias_sigma * n01(rng);
    s.errors.accel.bias[a] = f.accel_bias_sigma * n01(rng);
  }
  return c;
}

StaticAlignment run(const Case& c, std::optional<Grade> grade) {
  const Simulation sim = simulate(c.config);
  StaticAlignmentInputs in;
  in.noise.grade = grade;
  return align_static(sim.log, site_reference(c.config.site), in, AlignmentOptions{});
}

struct Tally {
  double sum_sq = 0.0;
  int n = 0;
  void add(double z) { sum_sq += z * z, ++n; }
  double rms() const { return n ? std::sqrt(sum_sq / n) : 0.0; }
};

constexpr int kSeeds = 3;

TEST(EveryGradeEveryRate, LevelsWithinItsSigmaAndGivesAHeadingOnlyWhereObservable) {
  for (const GradeNoise& g : kGradeNoise) {
    Tally level, heading;
    for (const double rate : kRates) {
      for (unsigned seed = 0; seed < kSeeds; ++seed) {
        const double lat = seed % 2 ? -35.0 : 48.0;
        const Case c = make_case(g, rate, seed, lat);
        SCOPED_TRACE(std::string(grade_name(g.grade)) + " at " + std::to_string(rate) + " Hz, seed " +
                     std::to_string(seed));
        const StaticAlignment a = run(c, g.grade);
        ASSERT_TRUE(a.ok()) << a.message;
        const EulerZyx& e = a.result.fine.euler_nb;
        const double z_roll = wrap_pi(e.roll_rad - c.truth.roll_rad) / a.sigma_rad.x();
        const double z_pitch = wrap_pi(e.pitch_rad - c.truth.pitch_rad) / a.sigma_rad.y();
        EXPECT_LT(std::abs(z_roll), 4.0) << "roll " << rad_to_deg(e.roll_rad) << " sigma "
                                         << rad_to_deg(a.sigma_rad.x());
        EXPECT_LT(std::abs(z_pitch), 4.0)
            << "pitch " << rad_to_deg(e.pitch_rad) << " sigma " << rad_to_deg(a.sigma_rad.y());
        level.add(z_roll);
        level.add(z_pitch);
        // The level σ never claims more than the accelerometer bias prior allows (∇/g).
        const double level_floor = a.result.model_used.accel.bias_sigma / units::kStandardGravity;
        EXPECT_GT(std::max(a.sigma_rad.x(), a.sigma_rad.y()), 0.5 * level_floor);
        if (g.grade == Grade::kNavigation) {
          ASSERT_EQ(a.status, AlignmentStatus::kOk) << a.message;
          const double z_yaw = wrap_pi(e.yaw_rad - c.truth.yaw_rad) / a.sigma_rad.z();
          EXPECT_LT(std::abs(z_yaw), 4.0) << "yaw error " << rad_to_deg(wrap_pi(e.yaw_rad - c.truth.yaw_rad))
                                          << " sigma " << rad_to_deg(a.sigma_rad.z());
          EXPECT_GE(a.sigma_rad.z(), a.final_prediction.heading_bias_floor_rad * (1.0 - 1e-9));
          heading.add(z_yaw);
        } else {
          // 10 deg/h and more of turn-on bias: no north from these gyros, the levelling alone.
          EXPECT_EQ(a.status, AlignmentStatus::kLevelled);
          EXPECT_FALSE(a.heading_observable);
        }
      }
    }
    std::printf("%-10s level: RMS of normalized errors %.2f over %d; heading %.2f over %d\n", grade_name(g.grade),
                level.rms(), level.n, heading.rms(), heading.n);
    // 30 normalized errors: the 99 % band of their RMS is 0.68–1.30; an honest but conservative
    // σ may lie below it (the priors are upper-half figures), an overconfident one never above.
    EXPECT_LT(level.rms(), 1.30) << grade_name(g.grade);
    EXPECT_GT(level.rms(), 0.2) << grade_name(g.grade) << ": a sigma far too wide is no answer either";
    if (heading.n) {
      EXPECT_LT(heading.rms(), 1.4) << grade_name(g.grade);
    }
  }
}

// Uncalibrated consumer MEMS at the datasheet extremes and the rates of the issue (10 Hz with a
// 2 Hz cutoff, 200 Hz): the fine stage diverged to a 90-180° roll with a 2° σ before it started
// the gyro bias from the data.
TEST(EveryGradeEveryRate, ConsumerGyroBiasesOfSeveralDegreesPerSecondDoNotDiverge) {
  const Eigen::Vector3d biases_deg_s[] = {{2.4, -0.75, 1.6}, {-1.9, 2.2, -0.8}, {15.0, -20.0, 8.0}};
  for (const double rate : {10.0, 200.0}) {
    for (const Eigen::Vector3d& b : biases_deg_s) {
      Case c = make_case(kGradeNoise[0], rate, 7, 45.0);
      c.truth = {deg_to_rad(1.6), deg_to_rad(1.0), deg_to_rad(75.0)};
      c.config.motion.C_b_n0 = C_b_n_from_euler(c.truth);
      c.config.errors.gyro.bias = b * units::kDegToRad;
      c.config.errors.accel.bias = Eigen::Vector3d(0.03, -0.05, 0.08) * units::kStandardGravity;  // ±80 mg on z
      SCOPED_TRACE(std::to_string(rate) + " Hz, gyro bias " + std::to_string(b.x()) + " deg/s");
      for (const std::optional<Grade> grade : {std::optional<Grade>(Grade::kConsumer), std::optional<Grade>()}) {
        const StaticAlignment a = run(c, grade);
        ASSERT_TRUE(a.ok()) << a.message;
        EXPECT_EQ(a.status, AlignmentStatus::kLevelled);
        EXPECT_TRUE(a.result.gyro_bias_start.used);
        const EulerZyx& e = a.result.fine.euler_nb;
        // The level error is ∇_h/g: 0.03 g and 0.05 g are 1.7° and 2.9° at most, inside 3σ of 40 mg.
        EXPECT_LT(std::abs(wrap_pi(e.roll_rad - c.truth.roll_rad)), 3.0 * a.sigma_rad.x());
        EXPECT_LT(std::abs(wrap_pi(e.pitch_rad - c.truth.pitch_rad)), 3.0 * a.sigma_rad.y());
        EXPECT_LT(a.sigma_rad.x(), deg_to_rad(5.0));
        // The gyro bias is found to within the Earth rate and the flicker (B = 20 deg/h).
        const Eigen::Vector3d miss = a.result.gyro_bias_start.bias - c.config.errors.gyro.bias;
        EXPECT_LT(miss.cwiseAbs().maxCoeff(), 2.0 * earth_rate_rad_s() + 3.0 * units::deg_h_to_rad_s(20.0))
            << miss.transpose();
      }
    }
  }
}

// A wrong prior (a consumer unit declared tactical) is found in the data before the filter runs;
// a unit with no grade at all gets the consumer fallback and is still levelled.
TEST(EveryGradeEveryRate, APriorTheDataViolateIsReplacedByTheData) {
  Case c = make_case(kGradeNoise[0], 100.0, 3, 23.0);
  c.config.errors.gyro.bias = Eigen::Vector3d(1.5, -2.0, 0.7) * units::kDegToRad;
  c.config.errors.accel.bias =
      Eigen::Vector3d(1.0, -2.0, 1.5) * 1e-3 * units::kStandardGravity;  // within the tactical 3 mg
  const StaticAlignment a = run(c, Grade::kTactical);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_TRUE(a.result.gyro_bias_start.prior_violated);
  EXPECT_EQ(a.status, AlignmentStatus::kLevelled);
  EXPECT_NE(a.message.find("far beyond the prior"), std::string::npos) << a.message;
  // Its accelerometers at consumer biases (tens of mg) under the tactical 3 mg prior: the vertical
  // bias, which the ZUPT observes, lies far beyond the prior, and so would the level σ: no result.
  c.config.errors.accel.bias = Eigen::Vector3d(10.0, -20.0, 40.0) * 1e-3 * units::kStandardGravity;
  const StaticAlignment wrong = run(c, Grade::kTactical);
  EXPECT_EQ(wrong.status, AlignmentStatus::kDiverged);
  EXPECT_NE(wrong.message.find("accelerometer bias z"), std::string::npos) << wrong.message;
  Case t = make_case(kGradeNoise[2], 100.0, 3, 23.0);
  const StaticAlignment fallback = run(t, std::nullopt);
  ASSERT_TRUE(fallback.ok()) << fallback.message;
  EXPECT_EQ(fallback.status, AlignmentStatus::kLevelled);
  EXPECT_LT(std::abs(wrap_pi(fallback.result.fine.euler_nb.roll_rad - t.truth.roll_rad)), 3.0 * fallback.sigma_rad.x());
}

}  // namespace
}  // namespace inswb::align
