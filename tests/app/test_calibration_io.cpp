// The calibration files both ways (app/calibration_io): what inswb writes, it reads back as the
// same model, σ and correction.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/json_io.hpp>

namespace inswb::app {
namespace {

TEST(CalibrationIo, AnAccelerometerCalibrationReadsBackAsWritten) {
  calib::AccelSession s;
  calib::AccelCalibration& c = s.calibration;
  c.model.bias = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
  c.model.scale_factor = Eigen::Vector3d(100e-6, -200e-6, 300e-6);
  c.model.misalignment(1, 0) = 1e-4;
  c.model.misalignment(2, 0) = -2e-4;
  c.model.misalignment(2, 1) = 3e-4;
  for (int i = 0; i < calib::kAccelParams; ++i) c.covariance(i, i) = std::pow(1e-5 * (i + 1), 2);
  c.sigma = c.covariance.diagonal().cwiseSqrt();
  const nlohmann::json j = accel_calibration_json(s, calib::AccelCalibrationOptions{}, false);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("inswb_calio_" + std::to_string(::getpid()) + ".json");
  write_json(path, j);
  const TriadCalibration back = load_calibration(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.triad, Triad::kAccel);
  EXPECT_FALSE(back.counts_input);
  EXPECT_TRUE(back.model.bias.isApprox(c.model.bias));
  EXPECT_TRUE(back.correction.isApprox(c.model.correction_matrix(), 1e-15));
  EXPECT_DOUBLE_EQ(back.bias_sigma.z(), 3e-5);
  EXPECT_DOUBLE_EQ(back.misalignment_sigma(2, 1), 9e-5);  // zy, the ninth parameter
  EXPECT_DOUBLE_EQ(back.misalignment_sigma_rms(), std::sqrt((49e-10 + 64e-10 + 81e-10) / 3.0));
}

TEST(CalibrationIo, AGyroCalibrationKeepsItsSixAngles) {
  TriadModel m;
  m.misalignment << 0, 1e-4, 2e-4, 3e-4, 0, 4e-4, 5e-4, 6e-4, 0;
  Eigen::Matrix<double, calib::kGyroParams, calib::kGyroParams> cov =
      Eigen::Matrix<double, calib::kGyroParams, calib::kGyroParams>::Zero();
  for (int i = 0; i < calib::kGyroParams; ++i) cov(i, i) = std::pow(1e-6 * (i + 1), 2);
  nlohmann::json j = gyro_model_json(m, cov, false);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("inswb_calio_g" + std::to_string(::getpid()) + ".json");
  write_json(path, j);
  const TriadCalibration back = load_calibration(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.triad, Triad::kGyro);
  EXPECT_DOUBLE_EQ(back.misalignment_sigma(0, 1), 7e-6);   // misalignment_xy is parameter 7
  EXPECT_DOUBLE_EQ(back.misalignment_sigma(2, 1), 12e-6);  // misalignment_zy is parameter 12
  EXPECT_TRUE(back.model.misalignment.isApprox(m.misalignment));
}

}  // namespace
}  // namespace inswb::app
