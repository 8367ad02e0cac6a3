// The site model pinned against GeographicLib's own WGS84 normal gravity.
#include <gtest/gtest.h>

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {
namespace {

constexpr double kGravityTol = 1e-12;  // same formula, only the ENU->NED sign flip differs

TEST(Site, NormalGravityMatchesGeographicLibAtTwoLatitudesAndOneHeight) {
  const auto& wgs84 = GeographicLib::NormalGravity::WGS84();
  for (double lat_deg : {23.0, -67.5}) {
    for (double h_m : {0.0, 1500.0}) {
      double gy = 0.0, gz = 0.0;
      wgs84.Gravity(lat_deg, h_m, gy, gz);
      const Eigen::Vector3d g_n = gravity_n({units::deg_to_rad(lat_deg), 0.0, h_m});
      EXPECT_NEAR(g_n.x(), gy, kGravityTol);
      EXPECT_NEAR(g_n.y(), 0.0, 0.0);
      EXPECT_NEAR(g_n.z(), -gz, kGravityTol);  // NED down = −(ENU up)
      EXPECT_GT(g_n.z(), 9.7);                 // points down
    }
  }
}

TEST(Site, PublishedSurfaceValues) {
  // WGS84 normal gravity at the equator and the pole (NIMA TR8350.2, Table 3.4):
  // γe = 9.7803253359 m/s², γp = 9.8321849378 m/s².
  EXPECT_NEAR(gravity_n({0.0, 0.0, 0.0}).norm(), 9.7803253359, 1e-9);
  EXPECT_NEAR(gravity_n({units::deg_to_rad(90.0), 0.0, 0.0}).norm(), 9.8321849378, 1e-9);
  // The vtk-headless note's test: SurfaceGravity(23°) = 9.788213155 m/s².
  EXPECT_NEAR(gravity_n({units::deg_to_rad(23.0), 0.0, 0.0}).norm(), 9.788213155, 1e-9);
}

TEST(Site, EarthRateProjection) {
  const double lat = units::deg_to_rad(34.246048);
  const Eigen::Vector3d w = omega_ie_n({lat, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(earth_rate_rad_s(), 7.292115e-5);  // WGS84 defining value
  EXPECT_NEAR(w.x(), 7.292115e-5 * std::cos(lat), 1e-18);
  EXPECT_EQ(w.y(), 0.0);
  EXPECT_NEAR(w.z(), -7.292115e-5 * std::sin(lat), 1e-18);  // northern hemisphere: points up
  EXPECT_GT(omega_ie_n({-lat, 0.0, 0.0}).z(), 0.0);         // southern hemisphere: points down
}

TEST(Site, RadiiOfCurvature) {
  // At the equator R_N = a(1 − e²), R_E = a (Groves 2013, eqs. 2.105–2.106).
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2 - f);
  EXPECT_NEAR(meridian_radius_m(0.0), a * (1 - e2), 1e-6);
  EXPECT_NEAR(transverse_radius_m(0.0), a, 1e-6);
}

}  // namespace
}  // namespace inswb
