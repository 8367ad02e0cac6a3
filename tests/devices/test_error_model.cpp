// The sensor error model u = N(I+S)(I+M)x + b and its correction x = K(u − b).
#include <gtest/gtest.h>

#include <inswb/devices/error_model.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {
namespace {

TriadModel example_model(double sensitivity) {
  TriadModel m;
  m.bias = Eigen::Vector3d(0.02, -0.01, 0.05) * sensitivity;
  m.scale_factor = Eigen::Vector3d(500e-6, -300e-6, 1200e-6);
  m.misalignment << 0, 0, 0, units::arcsec_to_rad(40), 0, 0, units::arcsec_to_rad(-25), units::arcsec_to_rad(60), 0;
  m.sensitivity = sensitivity;
  return m;
}

TEST(ErrorModel, RoundTripSi) {
  const TriadModel m = example_model(1.0);
  const Eigen::Vector3d x(0.3, -9.7, 1.2);
  EXPECT_LT((correct(m, apply(m, x)) - x).norm(), 1e-14);
  EXPECT_LT((m.correction_matrix() * m.forward_matrix() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(ErrorModel, RoundTripCounts) {
  const TriadModel m = example_model(2048.0 / units::kStandardGravity);  // 2048 LSB/g
  const Eigen::Vector3d x(0.0, 0.0, -9.80665);
  const Eigen::Vector3d u = apply(m, x);
  EXPECT_NEAR(u.z(), -2048.0 * (1 + 1200e-6) + m.bias.z() + m.sensitivity * (1 + 1200e-6) * 0.0, 0.05);
  EXPECT_LT((correct(m, u) - x).norm(), 1e-12);
}

TEST(ErrorModel, HandComputedForwardCase) {
  // S = diag(0.01, 0, 0), M(1,0) = 0.001 (y senses a little x): x = (1, 0, 0) gives
  // u = (1.01, 0.001, 0) + b.
  TriadModel m;
  m.scale_factor = Eigen::Vector3d(0.01, 0, 0);
  m.misalignment(1, 0) = 0.001;
  m.bias = Eigen::Vector3d(0.1, 0.2, 0.3);
  const Eigen::Vector3d u = apply(m, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(u.x(), 1.11, 1e-15);
  EXPECT_NEAR(u.y(), 0.201, 1e-15);
  EXPECT_NEAR(u.z(), 0.3, 1e-15);
}

TEST(ErrorModel, IncrementFormScalesBiasByInterval) {
  const TriadModel m = example_model(1.0);
  const Eigen::Vector3d dx(1e-3, 2e-3, -3e-3);
  const double dt = 0.01;
  EXPECT_LT((apply_increment(m, dx, dt) - apply(m, dx / dt) * dt).norm(), 1e-16);
}

}  // namespace
}  // namespace inswb
