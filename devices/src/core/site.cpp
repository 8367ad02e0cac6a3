#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>
#include <inswb/devices/error.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {

double earth_rate_rad_s() { return GeographicLib::Constants::WGS84_omega(); }

Eigen::Vector3d gravity_n(const Geodetic& site) {
  double gamma_north = 0.0, gamma_up = 0.0;  // GeographicLib: ENU components, gamma_up < 0
  GeographicLib::NormalGravity::WGS84().Gravity(units::rad_to_deg(site.lat_rad), site.h_m, gamma_north, gamma_up);
  return Eigen::Vector3d(gamma_north, 0.0, -gamma_up);
}

Eigen::Vector3d omega_ie_n(const Geodetic& site) {
  const double w = earth_rate_rad_s();
  return Eigen::Vector3d(w * std::cos(site.lat_rad), 0.0, -w * std::sin(site.lat_rad));
}

double meridian_radius_m(double lat_rad) {
  return GeographicLib::Ellipsoid::WGS84().MeridionalCurvatureRadius(units::rad_to_deg(lat_rad));
}

double transverse_radius_m(double lat_rad) {
  return GeographicLib::Ellipsoid::WGS84().TransverseCurvatureRadius(units::rad_to_deg(lat_rad));
}

SiteReference site_reference(const Geodetic& site) {
  SiteReference r;
  r.position = site;
  r.g_n = gravity_n(site);
  r.g_mps2 = r.g_n.norm();
  r.omega_ie_n = omega_ie_n(site);
  return r;
}

void validate_site(const Geodetic& site, const char* what) {
  if (!(std::abs(site.lat_rad) <= units::kPi / 2.0))
    throw InputError(std::string(what) + ": latitude must lie in [-90, 90] deg");
  if (!(std::abs(site.lon_rad) <= 2.0 * units::kPi))
    throw InputError(std::string(what) + ": longitude must lie in [-360, 360] deg");
  if (!(site.h_m > -12000.0 && site.h_m < 100000.0))
    throw InputError(std::string(what) + ": height must lie between -12 km and 100 km");
}

}  // namespace inswb
