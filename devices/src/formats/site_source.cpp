// BESTPOS (ID 42), INSPVAX (ID 1465) and NMEA GGA fixes. Field layouts: OEM7 Commands and Logs
// Reference, BESTPOS and INSPVAX log pages (height: above mean sea level, with the undulation);
// NMEA 0183 GGA (altitude above the geoid, geoid separation: h = altitude + separation).
#include <algorithm>
#include <cmath>
#include <inswb/devices/error.hpp>
#include <inswb/devices/site_source.hpp>
#include <inswb/devices/units.hpp>
#include <vector>

#include "novatel_records.hpp"
#include "text_scan.hpp"

namespace inswb {
namespace {

using detail::NovatelRecord;

enum Kind { kBest = 0, kIns = 1, kGga = 2 };
const char* const kKindName[3] = {"BESTPOS", "INSPVAX", "GGA"};

struct Fixes {
  std::vector<Geodetic> list[3];
  std::size_t skipped[3] = {};
  std::optional<GpsWeekTime> first_gps[3];
};

double number(const std::filesystem::path& path, const NovatelRecord& r, std::size_t i, const char* what) {
  double v = 0.0;
  if (i >= r.body.size() || !detail::parse_double(r.body[i].text, v) || !std::isfinite(v))
    detail::fail(path, r.number, 0, std::string(r.name) + ": " + what + " is missing or not a number");
  return v;
}

void need_fields(const std::filesystem::path& path, const NovatelRecord& r, std::size_t n) {
  if (r.body.size() < n)
    detail::fail(path, r.number, 0,
                 std::string(r.name) + ": " + std::to_string(r.body.size()) + " fields, at least " + std::to_string(n) +
                     " expected (truncated record?)");
}

std::optional<GpsWeekTime> header_time(const NovatelRecord& r) {
  if (r.week < 0) return std::nullopt;
  return GpsWeekTime{r.week, r.seconds};
}

Geodetic from_degrees(double lat_deg, double lon_deg, double h_m) {
  return {units::deg_to_rad(lat_deg), units::deg_to_rad(lon_deg), h_m};
}

// One position record; nullopt when it holds no solution.
std::optional<Geodetic> novatel_fix(const std::filesystem::path& path, const NovatelRecord& r, Kind kind) {
  if (r.is_binary()) {
    if (r.bytes.size() < 36) detail::fail(path, r.number, 0, std::string(kKindName[kind]) + ": body too short");
    const auto status = detail::le<std::uint32_t>(r.bytes, 0), pos_type = detail::le<std::uint32_t>(r.bytes, 4);
    const bool solved = kind == kBest ? status == 0 : (status == 2 || status == 3 || status == 6 || status == 7);
    if (!solved || pos_type == 0) return std::nullopt;
    const double und = detail::le<float>(r.bytes, 32);
    return from_degrees(detail::le<double>(r.bytes, 8), detail::le<double>(r.bytes, 16),
                        detail::le<double>(r.bytes, 24) + und);
  }
  need_fields(path, r, 6);
  const std::string_view status = r.body[0].text;
  const bool solved = kind == kBest ? status == "SOL_COMPUTED"
                                    : (status == "INS_SOLUTION_GOOD" || status == "INS_SOLUTION_FREE" ||
                                       status == "INS_ALIGNMENT_COMPLETE" || status == "INS_HIGH_VARIANCE");
  if (!solved || r.body[1].text == "NONE") return std::nullopt;
  return from_degrees(number(path, r, 2, "latitude"), number(path, r, 3, "longitude"),
                      number(path, r, 4, "height") + number(path, r, 5, "undulation"));
}

double nmea_angle(const std::filesystem::path& path, const NovatelRecord& r, std::size_t i, int degree_digits) {
  const std::string_view f = r.body[i].text;
  double dm = 0.0;
  if (f.size() < static_cast<std::size_t>(degree_digits) + 2 || !detail::parse_double(f, dm) || dm < 0.0)
    detail::fail(path, r.number, 0, "GGA: '" + detail::quote(f) + "' is not a (d)ddmm.mmmm angle");
  const double deg = std::floor(dm / 100.0), minutes = dm - 100.0 * deg;
  if (minutes >= 60.0) detail::fail(path, r.number, 0, "GGA: '" + detail::quote(f) + "' has 60 minutes or more");
  return deg + minutes / 60.0;
}

std::optional<Geodetic> gga_fix(const std::filesystem::path& path, const NovatelRecord& r) {
  need_fields(path, r, 12);
  if (r.body[5].text.empty() || r.body[5].text == "0") return std::nullopt;  // fix quality 0: no fix
  double lat = nmea_angle(path, r, 1, 2), lon = nmea_angle(path, r, 3, 3);
  if (r.body[2].text == "S")
    lat = -lat;
  else if (r.body[2].text != "N")
    detail::fail(path, r.number, 0, "GGA: latitude hemisphere '" + detail::quote(r.body[2].text) + "' is not N or S");
  if (r.body[4].text == "W")
    lon = -lon;
  else if (r.body[4].text != "E")
    detail::fail(path, r.number, 0, "GGA: longitude hemisphere '" + detail::quote(r.body[4].text) + "' is not E or W");
  const double altitude = number(path, r, 8, "altitude");
  if (r.body[10].text.empty()) {
    // --height alone is refused (it needs --lat) and --site-from reads this same sentence: the
    // site must come from the command line, its height made ellipsoidal by hand.
    char what[400];
    std::snprintf(what, sizeof what,
                  "GGA without geoid separation: the height above the WGS84 ellipsoid is unknown. Give the site as "
                  "--lat %.8f --lon %.8f --height H instead of --site-from, H = this altitude %.3f m + the geoid "
                  "separation at the site (e.g. from EGM2008)",
                  lat, lon, altitude);
    detail::fail(path, r.number, 0, what);
  }
  return from_degrees(lat, lon, altitude + number(path, r, 10, "geoid separation"));
}

int kind_of(const NovatelRecord& r) {
  if (r.is_binary()) return r.message_id == detail::kBestPos ? kBest : r.message_id == detail::kInsPvaX ? kIns : -1;
  if (r.kind == NovatelRecord::Kind::kNmea) return r.name.size() == 5 && r.name.substr(2) == "GGA" ? kGga : -1;
  return r.name == "BESTPOS" ? kBest : r.name == "INSPVAX" ? kIns : -1;
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

Eigen::Vector3d site_offset_neu_m(const Geodetic& a, const Geodetic& b) {
  const double dlon = std::remainder(b.lon_rad - a.lon_rad, 2.0 * 3.14159265358979323846);
  return {(b.lat_rad - a.lat_rad) * (meridian_radius_m(a.lat_rad) + a.h_m),
          dlon * (transverse_radius_m(a.lat_rad) + a.h_m) * std::cos(a.lat_rad), b.h_m - a.h_m};
}

SiteFix read_site_fix(const std::filesystem::path& path) {
  const detail::MappedText text(path);
  detail::NovatelScanner scanner(text.view(), path);
  NovatelRecord r;
  Fixes fixes;
  std::size_t records = 0;
  while (scanner.next(r)) {
    ++records;
    const int kind = kind_of(r);
    if (kind < 0) continue;
    if (!r.crc_ok)
      detail::fail(path, r.number, 0,
                   std::string(kKindName[kind]) + (kind == kGga ? ": bad NMEA checksum" : ": bad CRC"));
    const std::optional<Geodetic> g = kind == kGga ? gga_fix(path, r) : novatel_fix(path, r, static_cast<Kind>(kind));
    if (!g) {
      ++fixes.skipped[kind];
      continue;
    }
    validate_site(*g, (path.string() + ":" + std::to_string(r.number) + ": " + kKindName[kind]).c_str());
    if (fixes.list[kind].empty()) fixes.first_gps[kind] = header_time(r);
    fixes.list[kind].push_back(*g);
  }
  int use = -1;
  for (int k = 0; k < 3 && use < 0; ++k)
    if (!fixes.list[k].empty()) use = k;
  if (use < 0) {
    const std::size_t skipped = fixes.skipped[0] + fixes.skipped[1] + fixes.skipped[2];
    const std::string between = scanner.skipped_bytes() ? " (" + std::to_string(scanner.skipped_bytes()) +
                                                              " bytes that start no record skipped)"
                                                        : "";
    if (records == 0)
      detail::fail(path, 0, 0,
                   "no NovAtel or NMEA record at all (" + std::to_string(scanner.skipped_bytes()) +
                       " bytes, none starting one): this file gives no site");
    detail::fail(path, 0, 0,
                 skipped
                     ? std::to_string(skipped) + " BESTPOS/INSPVAX/GGA records, none with a position solution" + between
                     : "no BESTPOS, INSPVAX or GGA record: this file gives no site" + between);
  }
  const std::vector<Geodetic>& list = fixes.list[use];
  SiteFix fix;
  fix.source = path.string();
  fix.kind = kKindName[use];
  fix.fixes = list.size();
  fix.without_solution = fixes.skipped[use];
  fix.first_gps = fixes.first_gps[use];
  fix.skipped_bytes = scanner.skipped_bytes();
  std::vector<double> lat, lon, h;
  for (const Geodetic& g : list) {
    lat.push_back(g.lat_rad);
    lon.push_back(g.lon_rad);
    h.push_back(g.h_m);
  }
  fix.position = {median(lat), median(lon), median(h)};
  for (const Geodetic& g : list) {
    const Eigen::Vector3d d = site_offset_neu_m(fix.position, g);
    fix.horizontal_spread_m = std::max(fix.horizontal_spread_m, std::hypot(d.x(), d.y()));
    fix.vertical_spread_m = std::max(fix.vertical_spread_m, std::abs(d.z()));
  }
  if (fix.horizontal_spread_m > kMaxSiteSpreadM || fix.vertical_spread_m > kMaxSiteSpreadM)
    detail::fail(path, 0, 0,
                 "the " + fix.kind + " fixes spread over " +
                     std::to_string(std::lround(std::max(fix.horizontal_spread_m, fix.vertical_spread_m))) +
                     " m: the receiver moved; a static site is needed (give --lat/--lon/--height)");
  return fix;
}

}  // namespace inswb
