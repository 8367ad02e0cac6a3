#pragma once
// The site from a GNSS receiver's own records (docs/formats.md "Site from the receiver"): NovAtel
// BESTPOS or INSPVAX (ASCII or binary, in the IMU log itself or beside it) or NMEA GGA.
#include <cstddef>
#include <filesystem>
#include <inswb/devices/imu_log.hpp>
#include <inswb/devices/site.hpp>
#include <optional>
#include <string>

namespace inswb {

struct SiteFix {
  Geodetic position;                     // per-coordinate median of the fixes; h above the WGS84 ellipsoid
  std::string source;                    // the file
  std::string kind;                      // "BESTPOS", "INSPVAX" or "GGA": the records used
  std::size_t fixes = 0;                 // records with a position solution
  std::size_t without_solution = 0;      // records of that kind skipped (no solution, INS not aligned)
  double horizontal_spread_m = 0.0;      // largest horizontal distance of a fix from the median
  double vertical_spread_m = 0.0;        // largest |Δh| of a fix from the median
  std::optional<GpsWeekTime> first_gps;  // GPS time of the first fix used (NovAtel records)
  std::size_t skipped_bytes = 0;         // bytes between records that start none (replies, prompts), skipped
};

/// A static site must not wander further than this over the file: beyond it the receiver moved.
inline constexpr double kMaxSiteSpreadM = 50.0;

/// Reads the fixes of `path`: BESTPOS first, else INSPVAX, else GGA. Ellipsoidal height from the
/// receiver's height above the geoid plus its undulation (geoid separation). Bytes between records
/// that start none are skipped and counted. InputError naming the file and line for a bad CRC or
/// checksum on a position record, a GGA without geoid separation (the message gives the
/// --lat/--lon/--height that work instead), no fix at all, or fixes spread over more than kMaxSiteSpreadM.
SiteFix read_site_fix(const std::filesystem::path& path);

/// North, east and up distances from `a` to `b` [m], on the local radii of curvature at `a`.
Eigen::Vector3d site_offset_neu_m(const Geodetic& a, const Geodetic& b);

}  // namespace inswb
