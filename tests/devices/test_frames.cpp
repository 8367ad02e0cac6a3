// Direction tests for every frame convention (docs/conventions.md), hand-computed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {
namespace {

constexpr double kExactTol = 1e-12;  // closed-form trigonometry

TEST(Frames, NoseEastMapsBodyXToNavEast) {
  // Yaw +90° (nose east): body x (forward) is east = (0, 1, 0) in NED.
  const Eigen::Matrix3d C_b_n = C_b_n_from_euler({0.0, 0.0, units::deg_to_rad(90.0)});
  EXPECT_TRUE((C_b_n * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), kExactTol));
  // Body y (right wing) then points south.
  EXPECT_LT((C_b_n * Eigen::Vector3d::UnitY() - Eigen::Vector3d(-1, 0, 0)).norm(), kExactTol);
}

TEST(Frames, PositivePitchRaisesTheNose) {
  // Pitch +30°: the forward axis points up, i.e. has a negative down component.
  const Eigen::Matrix3d C_b_n = C_b_n_from_euler({0.0, units::deg_to_rad(30.0), 0.0});
  const Eigen::Vector3d fwd_n = C_b_n * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(fwd_n.z(), -0.5, kExactTol);
  EXPECT_NEAR(fwd_n.x(), std::sqrt(3.0) / 2.0, kExactTol);
}

TEST(Frames, PositiveRollLowersTheRightWing) {
  // Roll +30°: the right axis points down.
  const Eigen::Matrix3d C_b_n = C_b_n_from_euler({units::deg_to_rad(30.0), 0.0, 0.0});
  EXPECT_NEAR((C_b_n * Eigen::Vector3d::UnitY()).z(), 0.5, kExactTol);
}

TEST(Frames, EulerRoundTripIncludingYawNear180) {
  for (double yaw_deg : {-179.9, -90.0, 0.0, 45.0, 179.99, 180.0}) {
    for (double pitch_deg : {-80.0, -10.0, 0.0, 35.0, 89.0}) {
      for (double roll_deg : {-170.0, -20.0, 0.0, 60.0}) {
        const EulerZyx e{units::deg_to_rad(roll_deg), units::deg_to_rad(pitch_deg), units::deg_to_rad(yaw_deg)};
        const Eigen::Matrix3d C = C_b_n_from_euler(e);
        EXPECT_LT((C.transpose() * C - Eigen::Matrix3d::Identity()).norm(), kExactTol);
        const EulerZyx back = euler_from_C_b_n(C);
        EXPECT_LT((C_b_n_from_euler(back) - C).norm(), 1e-9);
        EXPECT_NEAR(wrap_pi(back.yaw_rad - e.yaw_rad), 0.0, 1e-9);
      }
    }
  }
}

TEST(Frames, MatchesEigenAngleAxisComposition) {
  const double r = 0.3, p = -0.4, y = 2.5;
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((C_b_n_from_euler({r, p, y}) - expected).norm(), kExactTol);
}

TEST(Frames, RotationAboutIsRightHanded) {
  // +90° about down (z) turns north into east.
  const Eigen::Matrix3d R = rotation_about(Eigen::Vector3d::UnitZ(), units::kPi / 2.0);
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kExactTol);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  EXPECT_LT((rotation_about(axis, 1.234) - Eigen::AngleAxisd(1.234, axis).toRotationMatrix()).norm(), 1e-14);
}

TEST(Frames, RotationFromVectorIsRightHandedAndExactAcrossTheSeriesSwitch) {
  // +90° about down (z) turns north into east, as rotation_about does.
  const Eigen::Matrix3d R = rotation_from_vector(Eigen::Vector3d(0.0, 0.0, units::kPi / 2.0));
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kExactTol);
  // A microradian about x (the size of a 600 Hz strapdown step): C(2,1) = sin a, C(1,1) = cos a.
  const Eigen::Matrix3d r = rotation_from_vector(Eigen::Vector3d(1e-6, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(r(2, 1), std::sin(1e-6));
  EXPECT_DOUBLE_EQ(r(1, 1), std::cos(1e-6));
  EXPECT_EQ(rotation_from_vector(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  // Both sides of a = 0.01, small and large angles, against Eigen's angle-axis form.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double a : {1e-12, 1e-5, 0.0099999, 0.01, 0.0100001, 0.3, 2.0, 3.1}) {
    const Eigen::Matrix3d ref = Eigen::AngleAxisd(a, axis).toRotationMatrix();
    const Eigen::Matrix3d got = rotation_from_vector(a * axis);
    EXPECT_LT((got - ref).cwiseAbs().maxCoeff(), 4e-16) << a;
    // Orthonormal to a few ε: the check's own product rounds three terms per element.
    EXPECT_LT((got * got.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15) << a;
  }
}

TEST(Frames, WrapAngles) {
  EXPECT_NEAR(wrap_pi(units::kPi), units::kPi, 0.0);
  EXPECT_NEAR(wrap_pi(-units::kPi), units::kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(3.0 * units::kPi / 2.0), -units::kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_two_pi(-0.5), 2.0 * units::kPi - 0.5, 1e-15);
}

TEST(Frames, SignedPermutationCheck) {
  Eigen::Matrix3d rfu_to_frd;  // PSINS x-Right y-Forward z-Up -> FRD
  rfu_to_frd << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  EXPECT_TRUE(is_signed_permutation(rfu_to_frd));
  EXPECT_TRUE(is_signed_permutation(Eigen::Matrix3d::Identity()));
  EXPECT_FALSE(is_signed_permutation(-Eigen::Matrix3d::Identity()));  // a reflection
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 1) = 1;
  EXPECT_FALSE(is_signed_permutation(bad));
}

}  // namespace
}  // namespace inswb
