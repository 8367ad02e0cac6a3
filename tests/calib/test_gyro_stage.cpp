// The gyro stage's own pieces (gyro_stage.hpp), each against a hand-computed case; the stage end
// to end is exercised by tests/app/test_gyro_cli.cpp on simulated sessions of known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/calib/gyro_stage.hpp>
#include <string>

namespace inswb::calib {
namespace {

TEST(GyroStage, AccelerometerFrameSigmaAddsMisalignmentTiltAndScaleInQuadrature) {
  TriadCalibration a;
  a.triad = Triad::kAccel;
  a.misalignment_sigma(1, 0) = a.misalignment_sigma(2, 0) = a.misalignment_sigma(2, 1) =
      1e-4;                                          // RMS 1e-4 over 3 angles
  a.bias_sigma = Eigen::Vector3d::Constant(9.8e-4);  // m/s²: a tilt of 1e-4 rad at g = 9.8
  a.scale_factor_sigma = Eigen::Vector3d::Constant(1e-4);
  EXPECT_NEAR(accel_axis_sigma_rad(a, 9.8), std::sqrt(3.0) * 1e-4, 1e-15);
  // The local gravity, not g0: the same bias tilts less where gravity is stronger.
  EXPECT_LT(accel_axis_sigma_rad(a, 9.83), accel_axis_sigma_rad(a, 9.78));
  // Counts: the bias σ is divided by the nominal sensitivity first.
  a.counts_input = true;
  a.model.sensitivity = 100.0;
  a.bias_sigma *= 100.0;
  EXPECT_NEAR(accel_axis_sigma_rad(a, 9.8), std::sqrt(3.0) * 1e-4, 1e-15);
}

TEST(GyroStage, NamedIndicesFollowTheParameterOrder) {
  EXPECT_EQ(std::string(gyro_parameter_name(kGyroBias + 2)), "bias_z");
  EXPECT_EQ(std::string(gyro_parameter_name(kGyroScale)), "scale_factor_x");
  const char* axes = "xyz";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c) {
        EXPECT_EQ(std::string(gyro_parameter_name(gyro_misalignment_index(r, c))),
                  std::string("misalignment_") + axes[r] + axes[c]);
      }
}

TEST(GyroStage, OptionsValidateThemselves) {
  GyroTableStageOptions t;
  EXPECT_FALSE(validate(t));
  t.segmentation.guard_s = -1.0;
  EXPECT_EQ(validate(t)->option, "segmentation.guard_s");
  GyroPosesStageOptions p;
  EXPECT_FALSE(validate(p));
  p.min_initial_rest_s = 0.0;
  EXPECT_EQ(validate(p)->option, "min_initial_rest_s");
}

}  // namespace
}  // namespace inswb::calib
