#include <cmath>
#include <cstdio>
#include <inswb/devices/error.hpp>
#include <inswb/devices/input_resolution.hpp>
#include <inswb/devices/novatel.hpp>
#include <inswb/devices/units.hpp>

namespace inswb {

bool format_carries_units(LogFormat format) {
  switch (format) {
    case LogFormat::kPsins:
    case LogFormat::kKfGins:
    case LogFormat::kBinary:
    case LogFormat::kNovatel:
    case LogFormat::kRosbag:
    case LogFormat::kRosbag2:
    case LogFormat::kMcap:
      return true;
    case LogFormat::kCsv:
    case LogFormat::kColumns:
      return false;
  }
  return false;
}

namespace {

// The words of `input` parsed, in the order a command line is checked.
ReadOptions parse_words(const InputOptions& input) {
  ReadOptions r;
  if (!input.format.empty()) r.format = parse_log_format(input.format);
  if (!input.columns.empty()) r.columns = parse_column_spec(input.columns);
  r.rate_hz = input.rate_hz;
  r.start_s = input.start_s;
  r.end_s = input.end_s;
  r.start_gps_s = input.start_gps_s;
  r.end_gps_s = input.end_gps_s;
  r.topic = input.topic;
  r.temp_topic = input.temp_topic;
  if (!input.imu_type.empty()) r.novatel_imu = parse_novatel_imu(input.imu_type).code;
  if (!input.gyro_unit.empty()) r.gyro_unit = parse_gyro_unit(input.gyro_unit);
  if (!input.accel_unit.empty()) r.accel_unit = parse_accel_unit(input.accel_unit);
  if (!input.time_unit.empty()) r.time_unit = parse_time_unit(input.time_unit);
  return r;
}

}  // namespace

ReadOptions resolve_read_options(const InputOptions& input, const DeviceProfile* profile) {
  ReadOptions r = parse_words(input);
  if (!profile) return r;
  if (profile->axes_declared) r.C_s_b = profile->C_s_b;
  // Only a format named by the user: a guessed one is not known here (a counts CSV stays counts).
  const bool own_units = r.format && format_carries_units(*r.format);
  if (!own_units && !r.gyro_unit && profile->gyro.output == Signal::kCounts) r.gyro_unit = GyroUnit::kCounts;
  if (!own_units && !r.accel_unit && profile->accel.output == Signal::kCounts) r.accel_unit = AccelUnit::kCounts;
  return r;
}

std::optional<Geodetic> site_of(const SiteCoordinates& given) {
  if (!given.lat_deg) {
    if (given.lon_deg || given.height_m) throw InputError("--lon/--height need --lat");
    return std::nullopt;
  }
  const Geodetic g{units::deg_to_rad(*given.lat_deg), units::deg_to_rad(given.lon_deg.value_or(0.0)),
                   given.height_m.value_or(0.0)};
  validate_site(g, "--lat/--lon/--height");
  return g;
}

Geodetic reconcile_site(const SiteCoordinates& given, const SiteFix& fix) {
  const std::optional<Geodetic> site = site_of(given);
  if (!site) return fix.position;
  const Eigen::Vector3d d = site_offset_neu_m(fix.position, *site);
  std::string what;
  auto check = [&](bool present, double metres, const char* name) {
    if (!present || std::abs(metres) <= kSiteAgreementM) return;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s differs by %.2f m; ", name, std::abs(metres));
    what += buf;
  };
  check(true, d.x(), "--lat");
  check(given.lon_deg.has_value(), d.y(), "--lon");
  check(given.height_m.has_value(), d.z(), "--height");
  if (!what.empty())
    throw InputError(
        fix.source, 0, 0,
        "the site of --site-from (" + fix.kind + ") and " + what + "drop one of them or make them agree within 1 m");
  return fix.position;
}

}  // namespace inswb
