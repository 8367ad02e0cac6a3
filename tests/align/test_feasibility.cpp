// The accuracy limits of static alignment against the table of notes/alignment-limits.md (its
// numbers were computed independently, at L = 23°, g = 9.788, Ω cos L = 13.845 °/h).
#include <gtest/gtest.h>

#include <inswb/align/feasibility.hpp>
#include <inswb/devices/units.hpp>

namespace inswb::align {
namespace {

using units::rad_to_deg;

FeasibilityInput imu(double eps_deg_h, double arw_deg_rth, double nabla_ug, double vrw) {
  FeasibilityInput in;
  in.lat_rad = units::deg_to_rad(23.0);
  in.g_mps2 = 9.788;
  in.gyro_bias = units::deg_h_to_rad_s(eps_deg_h);
  in.arw = units::deg_rth_to_rad_s_rthz(arw_deg_rth);
  in.accel_bias = units::ug_to_mps2(nabla_ug);
  in.vrw = vrw;
  return in;
}

const std::vector<double> kTimes = {60, 120, 300, 600};

TEST(Feasibility, PaperImuHeadingAndLevelling) {
  // Paper IMU: 0.3 °/h, 0.007 °/√h, 20 µg, 0.0288 (m/s)/√h -> heading 1.262/1.252/1.246/1.244°,
  // level bias 0.0011°, T* = 2 s.
  const Feasibility f = predict_alignment(imu(0.3, 0.007, 20, units::mps_rth_to_mps2_rthz(0.0288)), kTimes);
  const double table[4] = {1.262, 1.252, 1.246, 1.244};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rad_to_deg(f.heading_sigma_rad[i]), table[i], 0.0006) << kTimes[i];
  EXPECT_NEAR(rad_to_deg(f.heading_bias_floor_rad), 1.2415, 0.0006);
  EXPECT_NEAR(rad_to_deg(f.level_sigma_rad[3]), 0.0011, 0.0001);
  EXPECT_NEAR(f.crossover_s, 2.0, 0.3);
  EXPECT_TRUE(f.heading_observable);
}

TEST(Feasibility, NavigationGradeAndHg1700) {
  const Feasibility nav = predict_alignment(imu(0.003, 0.002, 25, units::mps_rth_to_mps2_rthz(0.002)), kTimes);
  const double nav_table[4] = {0.065, 0.047, 0.031, 0.024};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rad_to_deg(nav.heading_sigma_rad[i]), nav_table[i], 0.0006) << kTimes[i];
  EXPECT_NEAR(nav.crossover_s, 1600.0, 80.0);
  const Feasibility hg = predict_alignment(imu(1.0, 0.125, 1000, units::mps_rth_to_mps2_rthz(0.0198)), kTimes);
  const double hg_table[4] = {5.76, 5.02, 4.51, 4.33};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rad_to_deg(hg.heading_sigma_rad[i]), hg_table[i], 0.006) << kTimes[i];
}

TEST(Feasibility, ConsumerMemsAndPolesAreUnobservable) {
  const Feasibility mems = predict_alignment(imu(200, 0.2, 1000, units::mps_rth_to_mps2_rthz(0.2)), kTimes);
  EXPECT_FALSE(mems.heading_observable);  // 828° of bias term: the note says "no gyrocompassing"
  EXPECT_NE(mems.reason.find("cannot find north"), std::string::npos);
  EXPECT_NEAR(rad_to_deg(mems.heading_bias_floor_rad), 828.0, 1.0);
  FeasibilityInput pole = imu(0.003, 0.002, 25, 1e-5);
  pole.lat_rad = units::deg_to_rad(-89.5);
  EXPECT_FALSE(predict_alignment(pole, kTimes).heading_observable);
  pole.lat_rad = units::deg_to_rad(-60.0);  // southern latitudes are fine
  EXPECT_TRUE(predict_alignment(pole, kTimes).heading_observable);
}

}  // namespace
}  // namespace inswb::align
