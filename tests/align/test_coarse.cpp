// Coarse alignment: exact on noise-free data at any attitude and latitude, and the textbook
// errors (Titterton & Weston 2004, ch. 10) with the signs of our conventions for injected biases.
#include <gtest/gtest.h>

#include <inswb/align/coarse.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "scenario_builder.hpp"

namespace inswb::align {
namespace {

using units::deg_to_rad;

constexpr double kExactTol = 1e-12;  // closed form, double rounding only

SiteReference site(double lat_deg) { return site_reference({deg_to_rad(lat_deg), 0.0, 0.0}); }

TEST(Coarse, HandComputedLevelNorthFacing) {
  // Level, facing north at 45° N: f = (0, 0, −g), ω = Ω(cos L, 0, −sin L): C_b_n = I.
  const double W = 7.292115e-5, L = deg_to_rad(45.0);
  const CoarseSolution s = coarse_align({0, 0, -9.8}, {W * std::cos(L), 0, -W * std::sin(L)});
  EXPECT_LT((s.C_b_n - Eigen::Matrix3d::Identity()).norm(), kExactTol);
  EXPECT_NEAR(s.heading_leverage, std::cos(L), kExactTol);
}

TEST(Coarse, HandComputedNoseEast) {
  // Nose east: body y is south, so Earth rate's north part shows on −y: ω = (0, −Ω cos L, −Ω sin L).
  const double W = 7.292115e-5, L = deg_to_rad(30.0);
  const CoarseSolution s = coarse_align({0, 0, -9.8}, {0, -W * std::cos(L), -W * std::sin(L)});
  EXPECT_LT((s.C_b_n * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kExactTol);
  EXPECT_NEAR(s.euler_nb.yaw_rad, deg_to_rad(90.0), kExactTol);
}

TEST(Coarse, ExactAtTiltsOfTensOfDegreesYawNear180AndSouthernLatitudes) {
  for (double lat : {-67.0, -23.5, 0.5, 34.2, 80.0}) {
    for (const EulerZyx& e : {EulerZyx{deg_to_rad(35), deg_to_rad(-25), deg_to_rad(179.9)},
                              EulerZyx{deg_to_rad(-50), deg_to_rad(40), deg_to_rad(-179.9)},
                              EulerZyx{deg_to_rad(10), deg_to_rad(70), deg_to_rad(-90)}}) {
      const Eigen::Matrix3d C = C_b_n_from_euler(e);
      const SiteReference ref = site(lat);
      const CoarseSolution s = coarse_align(static_f_ib_b(C, ref), static_omega_ib_b(C, ref));
      EXPECT_LT((s.C_b_n - C).norm(), 1e-9) << "lat " << lat;  // 1e-6 deg is 1.7e-8 rad
      EXPECT_LT((s.C_b_n * s.C_b_n.transpose() - Eigen::Matrix3d::Identity()).norm(), kExactTol);
      EXPECT_NEAR(wrap_pi(s.euler_nb.yaw_rad - e.yaw_rad), 0.0, 1e-8);
    }
  }
}

TEST(Coarse, EastGyroBiasTurnsTheHeadingByMinusEpsilonOverOmegaCosL) {
  // Level, facing north: body y is east. An east bias ε tilts the computed east axis towards
  // −north, i.e. the estimated frame is turned by +ε/(Ω cos L) about down, so the body's yaw in it
  // comes out −ε/(Ω cos L) (small-angle; notes/alignment-limits.md gives the magnitude).
  const double L = deg_to_rad(23.0);
  const SiteReference ref = site(23.0);
  const double eps = units::deg_h_to_rad_s(0.3);
  const Eigen::Vector3d w = static_omega_ib_b(Eigen::Matrix3d::Identity(), ref) + Eigen::Vector3d(0, eps, 0);
  const CoarseSolution s = coarse_align(static_f_ib_b(Eigen::Matrix3d::Identity(), ref), w);
  const double expected = -std::atan(eps / (7.292115e-5 * std::cos(L)));
  EXPECT_NEAR(s.euler_nb.yaw_rad, expected, 1e-9);
  EXPECT_NEAR(units::rad_to_deg(s.euler_nb.yaw_rad), -1.2415, 5e-4);  // the note's 1.2415° for 0.3 deg/h
  EXPECT_NEAR(s.euler_nb.roll_rad, 0.0, kExactTol);                   // the gyros never touch the levelling
  EXPECT_NEAR(s.euler_nb.pitch_rad, 0.0, kExactTol);
}

TEST(Coarse, AccelBiasTiltsByNablaOverG) {
  // A north accelerometer bias ∇ (body x, level): f = (∇, 0, −g), so down leans towards −x and the
  // nose reads pitched up by ∇/g (θ = atan(∇/g)); an east bias rolls by −∇/g.
  const SiteReference ref = site(23.0);
  const double nabla = units::ug_to_mps2(20.0);
  const Eigen::Vector3d w = static_omega_ib_b(Eigen::Matrix3d::Identity(), ref);
  const Eigen::Vector3d f = static_f_ib_b(Eigen::Matrix3d::Identity(), ref);
  const CoarseSolution north = coarse_align(f + Eigen::Vector3d(nabla, 0, 0), w);
  EXPECT_NEAR(north.euler_nb.pitch_rad, std::atan(nabla / ref.g_mps2), 1e-12);
  const CoarseSolution east = coarse_align(f + Eigen::Vector3d(0, nabla, 0), w);
  EXPECT_NEAR(east.euler_nb.roll_rad, -std::atan(nabla / ref.g_mps2), 1e-12);
  EXPECT_NEAR(units::rad_to_deg(std::atan(nabla / ref.g_mps2)) * 3600.0, 4.13, 0.01);  // the note's 4.13" for 20 ug
}

TEST(Coarse, PoleAndDegenerateInputsAreRefused) {
  EXPECT_THROW(coarse_align(Eigen::Vector3d::Zero(), {1, 0, 0}), InsufficientDataError);
  EXPECT_THROW(coarse_align({0, 0, -9.8}, {0, 0, -7.29e-5}), InsufficientDataError);  // at the pole
  const SiteReference pole = site(89.999);
  EXPECT_LT(coarse_align(static_f_ib_b(Eigen::Matrix3d::Identity(), pole),
                         static_omega_ib_b(Eigen::Matrix3d::Identity(), pole))
                .heading_leverage,
            1e-4);
}

}  // namespace
}  // namespace inswb::align

namespace inswb::align {
namespace {

SimulationConfig imu500_static(double yaw_deg, double duration_s, std::uint64_t seed, bool noisy) {
  testsupport::ScenarioBuilder b;
  b.at_rate_hz(600).static_for_s(duration_s).at_site_deg(23.0, 120.2).attitude_deg(1.5, -0.8, yaw_deg).seed(seed);
  if (noisy) b.gyro_arw_deg_rth(0.007).accel_vrw_mps_rth(0.0288);  // paper Table 1
  return b.config();
}

TEST(CoarseRun, NoiseFreeIsExactThroughoutAndStopsWhenTheFirstWindowFills) {
  for (double yaw : {75.0, 179.99, -179.99}) {
    const CoarseRun r = run_coarse(simulate(imu500_static(yaw, 30.0, 1, false)).log);
    ASSERT_FALSE(r.history.empty());
    for (const auto& s : r.history) EXPECT_NEAR(wrap_pi(s.euler_nb.yaw_rad - units::deg_to_rad(yaw)), 0.0, 1e-9) << yaw;
    EXPECT_TRUE(r.stopped_by_rule);
    EXPECT_NEAR(r.stop_time_s, 10.0 - 0.1, 0.11);  // 100 outputs at 10 Hz: the first full window, across ±180° too
  }
}

TEST(CoarseRun, Imu500StopsByTheRuleWithTheHeadingNoiseOfTheTextbook) {
  // Heading noise of the cumulative mean: ARW / (Ω cos L √T) = 0.0303 rad/√s / √T at 23° N
  // (notes/alignment-limits.md); the rule fires when the 10 s yaw std falls below 0.1°.
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const CoarseRun r = run_coarse(simulate(imu500_static(75.0, 120.0, seed, true)).log);
    ASSERT_TRUE(r.stopped_by_rule) << seed;
    RecordProperty(
        "stop_seed" + std::to_string(seed),
        std::to_string(r.stop_time_s) + " s, yaw error " +
            std::to_string(units::rad_to_deg(wrap_pi(r.solution.euler_nb.yaw_rad - units::deg_to_rad(75.0)))) + " deg");
    EXPECT_GT(r.stop_time_s, 5.0);
    EXPECT_LT(r.stop_time_s, 90.0);
    EXPECT_LT(r.history.back().yaw_window_std_rad, units::deg_to_rad(0.1));
    const double sigma = units::deg_rth_to_rad_s_rthz(0.007) /
                         (7.292115e-5 * std::cos(units::deg_to_rad(23.0)) * std::sqrt(r.stop_time_s));
    EXPECT_NEAR(wrap_pi(r.solution.euler_nb.yaw_rad - units::deg_to_rad(75.0)), 0.0, 4.0 * sigma) << "seed " << seed;
    // Levelling from f alone: VRW / (g √T) per axis.
    const double tilt = units::mps_rth_to_mps2_rthz(0.0288) / (9.788 * std::sqrt(r.stop_time_s));
    EXPECT_NEAR(r.solution.euler_nb.roll_rad, units::deg_to_rad(1.5), 5.0 * tilt);
    EXPECT_NEAR(r.solution.euler_nb.pitch_rad, units::deg_to_rad(-0.8), 5.0 * tilt);
  }
}

TEST(CoarseRun, FixedDurationModeIgnoresTheRule) {
  CoarseOptions o;
  o.fixed_duration_s = 25.0;
  const CoarseRun r = run_coarse(simulate(imu500_static(75.0, 40.0, 2, true)).log, o);
  EXPECT_FALSE(r.stopped_by_rule);
  EXPECT_NEAR(r.stop_time_s, 25.0, 0.11);
  EXPECT_THROW(run_coarse(ImuLog{}), std::invalid_argument);
}

}  // namespace
}  // namespace inswb::align
