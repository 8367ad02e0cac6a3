#include <nlohmann/json.hpp>

#include "input_options.hpp"

#include <inswb/app/config_yaml.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/novatel.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <inswb/devices/units.hpp>

namespace inswb::app::detail {

void add_input_options(CLI::App& cmd, InputArgs& a, bool with_log) {
  if (with_log) cmd.add_option("LOG", a.log, "IMU log file")->required();
  cmd.add_option("--format", a.format, "csv|columns|kfgins|psins|bin|novatel|rosbag (guessed when absent)");
  cmd.add_option("--columns", a.columns, "columns file: ordered list t,ax,ay,az,...; CSV: map ax=acc_x,...");
  cmd.add_option("--rate", a.rate_hz, "sample rate [Hz] when the file has no time column");
  cmd.add_option("--start", a.start_s, "window start [s from the first sample]");
  cmd.add_option("--end", a.end_s, "window end [s from the first sample]");
  cmd.add_option("--start-gps", a.start_gps_s, "window start [GPS seconds of week] (logs with GPS time: NovAtel)");
  cmd.add_option("--end-gps", a.end_gps_s, "window end [GPS seconds of week]");
  cmd.add_option("--topic", a.topic, "ROS bag: the sensor_msgs/Imu topic (default: the only one)");
  cmd.add_option("--imu-type", a.imu_type, "NovAtel: the IMU type (stim300, isa100c, ...; needed for RAWIMUS)");
  cmd.add_option("--gyro-unit", a.gyro_unit, "rad/s|deg/s|deg/h|rad|deg|counts");
  cmd.add_option("--accel-unit", a.accel_unit, "m/s^2|g|mg|m/s|counts");
  cmd.add_option("--time-unit", a.time_unit,
                 "s|ms|us|ns: the time column's unit (csv, columns; default s, or the header's t[ms])");
  cmd.add_option("--profile", a.profile, "device profile YAML");
}

void add_site_options(CLI::App& cmd, SiteArgs& s) {
  cmd.add_option("--lat", s.lat_deg, "site latitude [deg]");
  cmd.add_option("--lon", s.lon_deg, "site longitude [deg]");
  cmd.add_option("--height", s.height_m, "site height above the WGS84 ellipsoid [m]");
  cmd.add_option("--site-from", s.site_from, "the site from a receiver's file: NovAtel BESTPOS/INSPVAX or NMEA GGA");
}

void add_force_option(CLI::App& cmd, InputArgs& a) {
  cmd.add_flag("--force", a.force, "compute even when the input checks name a unit mix-up (the result records the override)");
}

namespace {

nlohmann::json unit_check_outcome(const std::vector<Finding>& found, const std::string& source, const InputArgs& a,
                                  std::ostream& err) {
  nlohmann::json findings = nlohmann::json::array();
  std::vector<Finding> failed;
  for (const Finding& f : found) {
    findings.push_back({{"check", f.check}, {"verdict", verdict_name(f.verdict)}, {"message", f.message}});
    if (f.verdict == Verdict::kFail) failed.push_back(f);
  }
  for (const Finding& f : found)
    if (f.verdict == Verdict::kWarn && (failed.empty() || a.force))
      err << "inswb: warning: " << source << ": " << f.check << ": " << f.message << '\n';
  if (failed.empty()) return {{"status", "passed"}, {"findings", findings}};
  if (!a.force) {
    std::string what;
    for (const Finding& f : failed) what += (what.empty() ? "" : "; ") + f.check + ": " + f.message;
    throw InputError(source, 0, 0, "the input checks failed (fix the option they name, or give --force to compute anyway): " + what);
  }
  for (const Finding& f : failed) err << "inswb: warning: --force overrides the failed input check " << f.check << ": " << f.message << '\n';
  return {{"status", "overridden"}, {"findings", findings}};
}

InspectOptions unit_check_options(const ResolvedInput& in, const std::optional<Geodetic>& site) {
  InspectOptions o;
  o.site = site;
  o.profile = in.profile;
  return o;
}

}  // namespace

nlohmann::json check_input_units(const ImuLog& log, const InputArgs& a, const ResolvedInput& in, const std::optional<Geodetic>& site,
                                 std::ostream& err) {
  for (const std::string& note : log.notes) err << "inswb: warning: " << log.source << ": " << note << '\n';
  return unit_check_outcome(unit_check_findings(log, unit_check_options(in, site)), log.source, a, err);
}

nlohmann::json check_input_units(const LogView& view, const std::string& source, const InputArgs& a, const ResolvedInput& in,
                                 const std::optional<Geodetic>& site, std::ostream& err) {
  return unit_check_outcome(unit_check_findings(view, std::nullopt, unit_check_options(in, site)), source, a, err);
}

std::unique_ptr<MappedBinaryLog> map_if_plain(const InputArgs& a, const ResolvedInput& in) {
  if (is_stream_source(a.log)) return nullptr;
  const LogFormat format = in.read.format ? *in.read.format : guess_format(a.log, in.read);
  const bool identity_axes = !in.read.C_s_b || in.read.C_s_b->isIdentity();
  if (format != LogFormat::kBinary || !identity_axes || in.read.start_s || in.read.end_s || in.read.start_gps_s ||
      in.read.end_gps_s || !in.read.topic.empty() || in.read.novatel_imu || in.read.time_unit)
    return nullptr;
  auto mapped = std::make_unique<MappedBinaryLog>(a.log);
  if (mapped->view().gyro_signal == Signal::kCounts || mapped->view().accel_signal == Signal::kCounts) return nullptr;
  return mapped;
}

void refuse_output_onto_input(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    const bool same = std::filesystem::exists(output, ec) ? std::filesystem::equivalent(output, in, ec)
                                                          : std::filesystem::weakly_canonical(output, ec) == std::filesystem::weakly_canonical(in, ec);
    if (same) throw InputError(output.string(), 0, 0, "the output would replace the input " + in.string() + ": choose another output path");
  }
}

ResolvedInput resolve_input(const InputArgs& a) {
  ResolvedInput r;
  if (!a.format.empty()) r.read.format = parse_log_format(a.format);
  if (!a.columns.empty()) r.read.columns = parse_column_spec(a.columns);
  r.read.rate_hz = a.rate_hz;
  r.read.start_s = a.start_s;
  r.read.end_s = a.end_s;
  r.read.start_gps_s = a.start_gps_s;
  r.read.end_gps_s = a.end_gps_s;
  r.read.topic = a.topic;
  if (!a.imu_type.empty()) r.read.novatel_imu = parse_novatel_imu(a.imu_type).code;
  if (!a.gyro_unit.empty()) r.read.gyro_unit = parse_gyro_unit(a.gyro_unit);
  if (!a.accel_unit.empty()) r.read.accel_unit = parse_accel_unit(a.accel_unit);
  if (!a.time_unit.empty()) r.read.time_unit = parse_time_unit(a.time_unit);
  if (!a.profile.empty()) {
    r.profile = load_profile(a.profile);
    if (r.profile->axes_declared) r.read.C_s_b = r.profile->C_s_b;
    const bool own_units = r.read.format == LogFormat::kPsins || r.read.format == LogFormat::kKfGins || r.read.format == LogFormat::kBinary ||
                           r.read.format == LogFormat::kNovatel || r.read.format == LogFormat::kRosbag;
    if (!own_units && !r.read.gyro_unit && r.profile->gyro.output == Signal::kCounts) r.read.gyro_unit = GyroUnit::kCounts;
    if (!own_units && !r.read.accel_unit && r.profile->accel.output == Signal::kCounts) r.read.accel_unit = AccelUnit::kCounts;
  }
  return r;
}

namespace {

std::optional<Geodetic> site_of_options(const SiteArgs& s) {
  if (!s.lat_deg) {
    if (s.lon_deg || s.height_m) throw InputError("--lon/--height need --lat");
    return std::nullopt;
  }
  Geodetic g{units::deg_to_rad(*s.lat_deg), units::deg_to_rad(s.lon_deg.value_or(0.0)), s.height_m.value_or(0.0)};
  validate_site(g, "--lat/--lon/--height");
  return g;
}

// The coordinates given on the command line must name the receiver's site to within a metre.
void check_agreement(const SiteArgs& s, const Geodetic& given, const SiteFix& fix) {
  const Eigen::Vector3d d = site_offset_neu_m(fix.position, given);
  std::string what;
  auto check = [&](bool present, double metres, const char* name) {
    if (!present || std::abs(metres) <= kSiteAgreementM) return;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s differs by %.2f m; ", name, std::abs(metres));
    what += buf;
  };
  check(true, d.x(), "--lat");
  check(s.lon_deg.has_value(), d.y(), "--lon");
  check(s.height_m.has_value(), d.z(), "--height");
  if (!what.empty())
    throw InputError(fix.source, 0, 0, "the site of --site-from (" + fix.kind + ") and " + what +
                                           "drop one of them or make them agree within 1 m");
}

}  // namespace

std::optional<Geodetic> resolve_site(const SiteArgs& s) {
  const std::optional<Geodetic> given = site_of_options(s);
  if (s.site_from.empty()) return given;
  if (!s.fix) s.fix = std::make_shared<const SiteFix>(read_site_fix(s.site_from));
  if (given) check_agreement(s, *given, *s.fix);
  return s.fix->position;
}

Geodetic require_site(const SiteArgs& s, const ImuLog& log, const std::string& why) {
  if (const std::optional<Geodetic> g = resolve_site(s)) return *g;
  if (log.site) return *log.site;
  throw InputError(why + " (or --site-from the receiver's BESTPOS/GGA file)");
}

nlohmann::json input_options_json(const InputArgs& a, const SiteArgs& s) {
  nlohmann::json j = {{"log", a.log}};
  auto put = [&](const char* k, const std::string& v) { if (!v.empty()) j[k] = v; };
  auto put_num = [&](const char* k, const std::optional<double>& v) { if (v) j[k] = *v; };
  put("format", a.format);
  put("columns", a.columns);
  put("gyro_unit", a.gyro_unit);
  put("accel_unit", a.accel_unit);
  put("time_unit", a.time_unit);
  put("profile", a.profile);
  put_num("rate_hz", a.rate_hz);
  put_num("start_s", a.start_s);
  put_num("end_s", a.end_s);
  put_num("lat_deg", s.lat_deg);
  put_num("lon_deg", s.lon_deg);
  put_num("height_m", s.height_m);
  put("site_from", s.site_from);
  put("topic", a.topic);
  put("imu_type", a.imu_type);
  put_num("start_gps_s", a.start_gps_s);
  put_num("end_gps_s", a.end_gps_s);
  if (s.fix) {
    const SiteFix& f = *s.fix;
    j["site_from_fix"] = {{"records", f.kind}, {"fixes", f.fixes}, {"without_solution", f.without_solution},
                          {"lat_deg", units::rad_to_deg(f.position.lat_rad)}, {"lon_deg", units::rad_to_deg(f.position.lon_rad)},
                          {"height_m", f.position.h_m}, {"horizontal_spread_m", f.horizontal_spread_m},
                          {"vertical_spread_m", f.vertical_spread_m}};
    if (f.skipped_bytes > 0) j["site_from_fix"]["skipped_bytes"] = f.skipped_bytes;
  }
  if (a.force) j["force"] = true;
  return j;
}

void add_site_input(std::vector<std::filesystem::path>& inputs, const SiteArgs& site) {
  if (!site.site_from.empty()) inputs.emplace_back(site.site_from);
}

nlohmann::json log_json(const ImuLog& log) {
  nlohmann::json j = {{"time_base", time_base_name(log.time_base)}, {"samples", log.size()}};
  if (!log.device.empty()) j["device"] = log.device;
  if (!log.notes.empty()) j["reader_notes"] = log.notes;
  if (log.time_base == TimeBase::kGps && log.size() > 0) {
    const GpsWeekTime first = gps_week_time(log.t_ns.front()), last = gps_week_time(log.t_ns.back());
    j["first_gps"] = {{"week", first.week}, {"seconds", first.seconds}};
    j["last_gps"] = {{"week", last.week}, {"seconds", last.seconds}};
  }
  if (!log.imu_error.empty()) j["device_flagged_samples"] = log.device_flagged();
  return j;
}

}  // namespace inswb::app::detail
