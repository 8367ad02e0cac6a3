#pragma once
// The site: geodetic position, normal gravity and Earth rate, through GeographicLib (WGS84).
// GeographicLib is ENU with gravity "up" component gammaz < 0; this is the one adapter to NED.
#include <Eigen/Core>

namespace inswb {

struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;  // height above the WGS84 ellipsoid
};

/// The site and what a static IMU there senses, resolved in NED: built once per run
/// (site_reference) and passed down to every stage.
struct SiteReference {
  Geodetic position;
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();         // normal gravity vector [m/s²], NED
  double g_mps2 = 0.0;                                   // |g_n|
  Eigen::Vector3d omega_ie_n = Eigen::Vector3d::Zero();  // Earth rate in NED [rad/s]
};

/// WGS84 Earth rate Ω [rad/s] (GeographicLib::Constants::WGS84_omega(), the defining value).
double earth_rate_rad_s();
/// Normal gravity (gravitation plus centrifugal) at (lat, h), NED [m/s²]; its north component is
/// non-zero above the ellipsoid (GeographicLib::NormalGravity::WGS84().Gravity).
Eigen::Vector3d gravity_n(const Geodetic& site);
/// Ω (cos L, 0, −sin L) [rad/s] (Groves 2013, eq. 5.41).
Eigen::Vector3d omega_ie_n(const Geodetic& site);
/// Meridian radius of curvature R_N [m] (Groves 2013, eq. 2.105).
double meridian_radius_m(double lat_rad);
/// Transverse (prime-vertical) radius of curvature R_E [m] (Groves 2013, eq. 2.106).
double transverse_radius_m(double lat_rad);
/// Gravity and Earth rate at the site.
SiteReference site_reference(const Geodetic& site);
/// Throws InputError unless |lat| ≤ 90°, |lon| ≤ 360° and −12 km < h < 100 km.
void validate_site(const Geodetic& site, const char* what);

}  // namespace inswb
