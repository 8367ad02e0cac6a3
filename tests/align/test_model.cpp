// The fine filter's model built from what is known about the unit (align/model.hpp): the order of
// the sources and the bias rule, checked against hand-computed figures.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/align/model.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>

namespace inswb::align {
namespace {

using units::deg_h_to_rad_s;
using units::ug_to_mps2;

DeviceProfile sheet(double arw, double b_gyro, double vrw, double b_accel) {
  DeviceProfile p;
  p.spec.gyro_arw = arw;
  p.spec.gyro_bias_instability = b_gyro;
  p.spec.accel_vrw = vrw;
  p.spec.accel_bias_instability = b_accel;
  return p;
}

TriadCalibration gyro_calibration(double bias_sigma_rad_s, double sf_sigma) {
  TriadCalibration c;
  c.triad = Triad::kGyro;
  c.bias_sigma = Eigen::Vector3d::Constant(bias_sigma_rad_s);
  c.scale_factor_sigma = Eigen::Vector3d::Constant(sf_sigma);
  return c;
}

TEST(FineModelRule, FlickerAloneGivesTwoAndAHalfTimesTheBiasInstability) {
  NoiseDescription d;
  d.profile = sheet(1e-5, deg_h_to_rad_s(0.3), 1e-4, ug_to_mps2(20.0));
  const SourcedFineModel m = fine_model(d);
  EXPECT_DOUBLE_EQ(m.model.gyro.bias_sigma, 2.5 * deg_h_to_rad_s(0.3));
  EXPECT_DOUBLE_EQ(m.model.accel.bias_sigma, 2.5 * ug_to_mps2(20.0));
  EXPECT_DOUBLE_EQ(m.model.gyro.scale_sigma, 1e-3);  // 1000 ppm when no calibration says more
  EXPECT_EQ(m.gyro_bias_source, "bias instability (2.5 B)");
  EXPECT_FALSE(m.gyro_bias_defaulted);
}

TEST(FineModelRule, CalibrationSigmaAndFlickerAddInQuadrature) {
  NoiseDescription d;
  d.profile = sheet(1e-5, deg_h_to_rad_s(0.4), 1e-4, ug_to_mps2(20.0));
  d.calibrations = {gyro_calibration(deg_h_to_rad_s(0.3), 50e-6)};
  const SourcedFineModel m = fine_model(d);
  // √(0.3² + (2.5 · 0.4)²) = √(0.09 + 1) = 1.04403 deg/h.
  EXPECT_NEAR(m.model.gyro.bias_sigma, deg_h_to_rad_s(1.0440307), deg_h_to_rad_s(1e-6));
  EXPECT_DOUBLE_EQ(m.model.gyro.scale_sigma, 50e-6);
  EXPECT_EQ(m.gyro_bias_source, "calibration sigma and bias instability");
  EXPECT_EQ(m.accel_bias_source, "bias instability (2.5 B)");  // no accelerometer calibration given
}

TEST(FineModelRule, ACountsCalibrationsSigmaIsDividedByItsSensitivity) {
  NoiseDescription d;
  d.profile = sheet(1e-5, 0.0, 1e-4, 0.0);
  TriadCalibration c = gyro_calibration(100.0, 1e-4);  // 100 counts at 1e6 counts per rad/s
  c.counts_input = true;
  c.model.sensitivity = 1e6;
  d.calibrations = {c};
  EXPECT_DOUBLE_EQ(fine_model(d).model.gyro.bias_sigma, 1e-4);
}

TEST(FineModelRule, RepeatabilityOfTheSheetWhenNoCalibration) {
  NoiseDescription d;
  d.profile = sheet(1e-5, deg_h_to_rad_s(0.4), 1e-4, 0.0);
  d.profile->spec.gyro_bias_repeatability = deg_h_to_rad_s(3.0);
  // √(3² + 1²) deg/h.
  EXPECT_NEAR(fine_model(d).model.gyro.bias_sigma, deg_h_to_rad_s(std::sqrt(10.0)), 1e-15);
}

TEST(FineModelRule, WhiteNoiseComesFromNoiseJsonThenTheSheetThenTheLog) {
  NoiseDescription d;
  d.profile = sheet(2e-5, 0.0, 3e-4, 0.0);
  d.log_noise = LogNoise{Eigen::Vector3d::Constant(7e-5), Eigen::Vector3d::Constant(7e-4)};
  d.measured = MeasuredNoise{};  // noise.json with the gyro only: one axis resolved, one bounded
  d.measured->axes.push_back({Triad::kGyro, {1e-5, 1.1e-5, true}, {}});
  d.measured->axes.push_back({Triad::kGyro, {0.0, 1e-5, false}, {}});
  const SourcedFineModel m = fine_model(d);
  EXPECT_DOUBLE_EQ(m.model.gyro.white, 1e-5);
  EXPECT_EQ(m.gyro_white_source, "noise.json");
  EXPECT_DOUBLE_EQ(m.model.accel.white, 3e-4);
  EXPECT_EQ(m.accel_white_source, "profile spec sheet");
  EXPECT_FALSE(d.needs_log_noise());
  NoiseDescription bare;
  EXPECT_TRUE(bare.needs_log_noise());
  bare.log_noise = LogNoise{Eigen::Vector3d(1e-5, 2e-5, 2e-5), Eigen::Vector3d::Constant(7e-4)};
  const SourcedFineModel fromlog = fine_model(bare);
  EXPECT_DOUBLE_EQ(fromlog.model.gyro.white, std::sqrt((1e-10 + 4e-10 + 4e-10) / 3.0));  // RMS over the axes
  EXPECT_EQ(fromlog.gyro_white_source, "estimated from the log itself (first differences)");
}

TEST(FineModelRule, MeasuredFiguresAreTheRmsOverTheAxesWithBoundsForWhatIsUnresolved) {
  MeasuredNoise m;
  m.axes.push_back({Triad::kAccel, {3e-4, 3.1e-4, true}, {2e-5, 3e-5, true}});
  m.axes.push_back({Triad::kAccel, {4e-4, 4.1e-4, true}, {0.0, 1e-5, false}});
  EXPECT_DOUBLE_EQ(m.white(Triad::kAccel), std::sqrt((9e-8 + 16e-8) / 2.0));
  EXPECT_DOUBLE_EQ(m.bias_instability(Triad::kAccel), std::sqrt((4e-10 + 1e-10) / 2.0));  // the bound, not 0
  EXPECT_DOUBLE_EQ(m.white(Triad::kGyro), 0.0);
}

TEST(FineModelRule, NothingKnownFallsBackToTheWidestGradeAndSaysSo) {
  NoiseDescription d;
  d.log_noise = LogNoise{Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(1e-3)};
  const SourcedFineModel m = fine_model(d);
  EXPECT_DOUBLE_EQ(m.model.gyro.bias_sigma, grade_figures(Grade::kConsumer).gyro_bias_sigma);
  EXPECT_TRUE(m.gyro_bias_defaulted);
  EXPECT_NE(m.gyro_bias_source.find("give --grade"), std::string::npos);
  d.grade = Grade::kTactical;
  const SourcedFineModel t = fine_model(d);
  EXPECT_DOUBLE_EQ(t.model.gyro.bias_sigma, grade_figures(Grade::kTactical).gyro_bias_sigma);
  EXPECT_FALSE(t.gyro_bias_defaulted);
}

TEST(FineModelRule, NoWhiteNoiseAnywhereIsAnInputError) { EXPECT_THROW(fine_model(NoiseDescription{}), InputError); }

}  // namespace
}  // namespace inswb::align
