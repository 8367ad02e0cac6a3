// The inertial-frame (i0) coarse alignment: exact on noise-free data, and stable on the real
// disturbed-base PSINS log where the analytic solution wanders by degrees.
#include <gtest/gtest.h>

#include <inswb/align/coarse.hpp>
#include <inswb/align/disturbance.hpp>
#include <inswb/align/inertial_coarse.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"
#include "shared_data.hpp"

namespace inswb::align {
namespace {

using testsupport::ScenarioBuilder;
using units::deg_to_rad;
using units::rad_to_deg;

TEST(InertialCoarse, NoiseFreeStaticIsExactAtAnyAttitudeAndLatitude) {
  for (double lat : {-45.0, 23.0, 60.0}) {
    for (const EulerZyx& e :
         {EulerZyx{deg_to_rad(20), deg_to_rad(-15), deg_to_rad(179.5)}, EulerZyx{0, 0, deg_to_rad(-60)}}) {
      const SimulationConfig c =
          ScenarioBuilder().at_rate_hz(100).static_for_s(120).at_site_deg(lat).attitude(e).increments().config();
      const InertialCoarseSolution s = inertial_coarse_align(simulate(c).log, site_reference(c.site));
      // Heading comes from 120 s of Earth rotation (0.5°): 1e-6 rad is the integration's level.
      EXPECT_LT((s.C_b_n - c.motion.C_b_n0).norm(), 1e-6) << "lat " << lat;
      EXPECT_LT(s.fit_residual, 1e-6);
    }
  }
}

TEST(InertialCoarseRealData, LaserGyroOnADisturbedBaseGivesAStableHeading) {
  // shared/data/align/psins_lasergyro.imu: a navigation-grade IMU in a vehicle with people moving
  // (data README). Consecutive 300 s windows must agree within 0.05° in heading (issue 5), at the
  // heading of the file's own header (yaw0 = −90.6° in PSINS's ENU, i.e. 90.6° clockwise from north).
  INSWB_SHARED_DATA_OR_SKIP(file, "align/psins_lasergyro.imu");
  ReadOptions r;
  Eigen::Matrix3d rfu_to_frd;
  rfu_to_frd << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  r.C_s_b = rfu_to_frd;
  const ImuLog log = read_imu_log(file, r);
  ASSERT_TRUE(log.site.has_value());
  std::vector<double> heading_deg, analytic_deg;
  for (double w0 = 0.0; w0 + 300.0 <= 1847.0; w0 += 300.0) {
    const ImuLog window = slice_relative(log, w0, w0 + 300.0);
    heading_deg.push_back(
        rad_to_deg(wrap_two_pi(inertial_coarse_align(window, site_reference(*log.site)).euler_nb.yaw_rad)));
    const ImuLog rates = to_rates(window);
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < rates.size(); ++k) {
      f += rates.sample(k).accel;
      w += rates.sample(k).gyro;
    }
    analytic_deg.push_back(rad_to_deg(wrap_two_pi(coarse_align(f, w).euler_nb.yaw_rad)));
  }
  ASSERT_EQ(heading_deg.size(), 6u);
  double analytic_spread = 0.0;
  for (std::size_t i = 0; i < heading_deg.size(); ++i) {
    RecordProperty("window" + std::to_string(i),
                   std::to_string(heading_deg[i]) + " deg (analytic " + std::to_string(analytic_deg[i]) + ")");
    EXPECT_NEAR(heading_deg[i], 90.6, 0.1) << i;
    if (i > 0) {
      EXPECT_LT(std::abs(heading_deg[i] - heading_deg[i - 1]), 0.05) << "windows " << i - 1 << " and " << i;
    }
    analytic_spread = std::max(analytic_spread, std::abs(analytic_deg[i] - analytic_deg[0]));
  }
  EXPECT_GT(analytic_spread, 1.0);  // why the inertial-frame method exists (data README: several degrees)
}

}  // namespace
}  // namespace inswb::align

namespace inswb::align {
namespace {

TEST(Disturbance, QuietSimulationAndEngineVibrationAndTheRealDisturbedLog) {
  SimulationConfig c;
  c.rate_hz = 600;
  c.duration_s = 120;
  c.site = {deg_to_rad(23.0), 0.0, 0.0};
  c.gyro_noise.white = units::deg_rth_to_rad_s_rthz(0.007);
  c.accel_noise.white = units::mps_rth_to_mps2_rthz(0.0288);
  DisturbanceOptions o;
  o.gyro_arw = c.gyro_noise.white;
  o.accel_vrw = c.accel_noise.white;
  const DisturbanceReport quiet = detect_disturbance(simulate(c).log, o);
  EXPECT_FALSE(quiet.disturbed) << quiet.summary;
  EXPECT_NEAR(quiet.gyro_ratio, 1.0, 0.3);  // white noise alone: the expectation itself (119 means: ±13 %)
  EXPECT_NEAR(quiet.accel_ratio, 1.0, 0.3);
  // A 25 Hz engine averages out within a second: still quiet, which is right for the analytic method.
  c.vibration.fundamental_hz = 25.0;
  c.vibration.accel_amplitude = Eigen::Vector3d(0.05, 0.05, 0.2);
  EXPECT_FALSE(detect_disturbance(simulate(c).log, o).disturbed);
  // The PSINS vehicle with people moving: far beyond a navigation-grade sensor's own noise.
  INSWB_SHARED_DATA_OR_SKIP(file, "align/psins_lasergyro.imu");
  DisturbanceOptions laser;
  laser.gyro_arw = units::deg_rth_to_rad_s_rthz(0.002);  // devices/profiles/psins_lasergyro.yaml
  laser.accel_vrw = units::ug_rthz_to_mps2_rthz(20.0);
  const DisturbanceReport r = detect_disturbance(read_imu_log(file, {}), laser);
  EXPECT_TRUE(r.disturbed) << r.summary;
  EXPECT_GT(r.gyro_ratio, 20.0) << r.summary;
  RecordProperty("laser", r.summary);
}

}  // namespace
}  // namespace inswb::align
