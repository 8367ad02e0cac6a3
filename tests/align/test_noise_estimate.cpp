// The white noise of a static log estimated from the log itself, against simulated truth, and the
// grade figures against the ranges they quote.
#include <gtest/gtest.h>

#include <inswb/align/noise_estimate.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/grade.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <stdexcept>

#include "scenario_builder.hpp"

namespace inswb::align {
namespace {

using testsupport::ScenarioBuilder;

TEST(NoiseFromLog, WhiteNoiseDensityIsRecoveredDespiteBiasAndDrift) {
  SimulationConfig c;
  c.rate_hz = 400;
  c.duration_s = 300;
  c.site = {units::deg_to_rad(40.0), 0.0, 0.0};
  c.gyro_noise.white = 2e-4;        // rad/s/√Hz
  c.accel_noise.white = 5e-4;       // m/s²/√Hz
  c.gyro_noise.random_walk = 1e-6;  // a slow drift the differences must ignore
  c.errors.gyro.bias = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  c.seed = 5;
  const LogNoise n = white_noise_from_log(simulate(c).log);
  // 120 000 differences: the MAD σ has a relative standard error of about 1.17/√(2·N) ≈ 0.25 %;
  // neighbouring differences share a sample, which at most doubles it. 2 % is ≥ 4σ.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(n.gyro_white[a] / 2e-4, 1.0, 0.02) << a;
    EXPECT_NEAR(n.accel_white[a] / 5e-4, 1.0, 0.02) << a;
  }
}

TEST(NoiseFromLog, TooShortOrIncompleteLogsAreRefused) {
  const SimulationConfig c = ScenarioBuilder().at_rate_hz(100).static_for_s(0.5).at_site({0.5, 0.0, 0.0}).config();
  EXPECT_THROW(white_noise_from_log(simulate(c).log), InsufficientDataError);
}

TEST(GradeBias, FiguresLieInsideTheQuotedRangesAndGrowWithTheGrade) {
  const GradeFigures &nav = grade_figures(Grade::kNavigation), &tac = grade_figures(Grade::kTactical),
                     &ind = grade_figures(Grade::kIndustrial), &con = grade_figures(Grade::kConsumer);
  EXPECT_NEAR(nav.gyro_bias_sigma, units::deg_h_to_rad_s(0.01), 1e-15);
  EXPECT_GE(tac.gyro_bias_sigma, units::deg_h_to_rad_s(1.0));
  EXPECT_LE(tac.gyro_bias_sigma, units::deg_h_to_rad_s(100.0));
  EXPECT_LT(nav.gyro_bias_sigma, tac.gyro_bias_sigma);
  EXPECT_LT(tac.gyro_bias_sigma, ind.gyro_bias_sigma);
  EXPECT_LT(ind.gyro_bias_sigma, con.gyro_bias_sigma);
  EXPECT_LT(nav.accel_bias_sigma, tac.accel_bias_sigma);
  EXPECT_LT(ind.accel_bias_sigma, con.accel_bias_sigma);
  // Consumer MEMS datasheets: zero-rate offsets of 1-20 deg/s, accelerometer offsets of 25-80 mg.
  EXPECT_GE(con.gyro_bias_sigma, units::deg_s_to_rad_s(1.0));
  EXPECT_LE(con.gyro_bias_sigma, units::deg_s_to_rad_s(5.0));
  EXPECT_GE(con.accel_bias_sigma, 0.025 * units::kStandardGravity);
  EXPECT_LE(con.accel_bias_sigma, 0.080 * units::kStandardGravity);
  for (const Grade g : {Grade::kNavigation, Grade::kTactical, Grade::kIndustrial, Grade::kConsumer})
    EXPECT_EQ(grade_from_name(grade_name(g)), g);
  EXPECT_FALSE(grade_from_name("military"));
}

}  // namespace
}  // namespace inswb::align
