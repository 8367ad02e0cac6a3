#pragma once
// What the user said about an input, resolved (docs/cli.md "Input options"): the words of the input
// options and a device profile become the readers' ReadOptions, and a site given by coordinates is
// reconciled with a receiver's fix. The CLI binds its options to these structs.
#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/site_source.hpp>
#include <optional>
#include <string>

namespace inswb {

/// The input options of every log, as the user spells them; an empty word is not given.
struct InputOptions {
  std::string format;   // csv|columns|kfgins|psins|bin|novatel|rosbag|rosbag2|mcap (else guessed from the file)
  std::string columns;  // parse_column_spec's order or header map
  std::string gyro_unit, accel_unit, time_unit;
  std::string imu_type;    // NovAtel IMU type (RAWIMUS)
  std::string topic;       // ROS bag topic
  std::string temp_topic;  // ROS bag: its sensor_msgs/Temperature topic
  std::optional<double> rate_hz, start_s, end_s, start_gps_s, end_gps_s;
};

/// True for the formats whose files state their own units (PSINS, KF-GINS, binary, NovAtel, ROS
/// bags): a profile's counts output does not make them counts.
bool format_carries_units(LogFormat format);

/// The ReadOptions of `input` with `profile` (nullptr: none). The words are parsed (InputError names
/// the valid ones); a profile that declares its axes gives C_s_b; unless `input` names a format that
/// carries its units, a triad the profile says outputs counts is read as counts where no unit is given.
ReadOptions resolve_read_options(const InputOptions& input, const DeviceProfile* profile);

/// A site given by coordinates [deg, deg, m above the WGS84 ellipsoid]; longitude and height are 0
/// when not given.
struct SiteCoordinates {
  std::optional<double> lat_deg, lon_deg, height_m;
};

/// The site `given` names; nullopt without a latitude. InputError when a longitude or height
/// comes without a latitude, or the site is out of range (validate_site).
std::optional<Geodetic> site_of(const SiteCoordinates& given);

/// How far coordinates given with a receiver's file may lie from its fix in each of north, east
/// and up [m] and still name the same site.
inline constexpr double kSiteAgreementM = 1.0;

/// The receiver's fix, checked against the coordinates given with it: each given coordinate must
/// lie within kSiteAgreementM of the fix along its own axis (latitude north, longitude east, height
/// up; nothing given: nothing to check). InputError at the fix's file naming every one that differs.
Geodetic reconcile_site(const SiteCoordinates& given, const SiteFix& fix);

}  // namespace inswb
