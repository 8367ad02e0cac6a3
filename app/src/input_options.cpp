#include "input_options.hpp"

#include <inswb/app/config_yaml.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/units.hpp>
#include <nlohmann/json.hpp>
#include <ostream>

namespace inswb::app::detail {

void add_input_options(CLI::App& cmd, InputArgs& a, bool with_log) {
  if (with_log) cmd.add_option("LOG", a.log, "IMU log file")->required();
  InputOptions& o = a.options;
  cmd.add_option("--format", o.format,
                 "csv|columns|kfgins|psins|bin|novatel|rosbag|rosbag2|mcap (guessed when absent)");
  cmd.add_option("--columns", o.columns, "columns file: ordered list t,ax,ay,az,...; CSV: map ax=acc_x,...");
  cmd.add_option("--rate", o.rate_hz, "sample rate [Hz] when the file has no time column");
  cmd.add_option("--start", o.start_s, "window start [s from the first sample]");
  cmd.add_option("--end", o.end_s, "window end [s from the first sample]");
  cmd.add_option("--start-gps", o.start_gps_s, "window start [GPS seconds of week] (logs with GPS time: NovAtel)");
  cmd.add_option("--end-gps", o.end_gps_s, "window end [GPS seconds of week]");
  cmd.add_option("--topic", o.topic, "ROS bag: the sensor_msgs/Imu topic (default: the only one)");
  cmd.add_option("--temp-topic", o.temp_topic,
                 "ROS bag: a sensor_msgs/Temperature topic, the log's temperature channel");
  cmd.add_option("--imu-type", o.imu_type, "NovAtel: the IMU type (stim300, isa100c, ...; needed for RAWIMUS)");
  cmd.add_option("--gyro-unit", o.gyro_unit, "rad/s|deg/s|deg/h|rad|deg|counts");
  cmd.add_option("--accel-unit", o.accel_unit, "m/s^2|g|mg|m/s|counts");
  cmd.add_option("--time-unit", o.time_unit,
                 "s|ms|us|ns: the time column's unit (csv, columns; default s, or the header's t[ms])");
  cmd.add_option("--profile", a.profile, "device profile YAML");
}

void add_site_options(CLI::App& cmd, SiteArgs& s) {
  cmd.add_option("--lat", s.coordinates.lat_deg, "site latitude [deg]");
  cmd.add_option("--lon", s.coordinates.lon_deg, "site longitude [deg]");
  cmd.add_option("--height", s.coordinates.height_m, "site height above the WGS84 ellipsoid [m]");
  cmd.add_option("--site-from", s.site_from, "the site from a receiver's file: NovAtel BESTPOS/INSPVAX or NMEA GGA");
}

void add_force_option(CLI::App& cmd, InputArgs& a) {
  cmd.add_flag("--force", a.force,
               "compute even when the input checks name a unit mix-up (the result records the override)");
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
    throw InputError(source, 0, 0,
                     "the input checks failed (fix the option they name, or give --force to compute anyway): " + what);
  }
  for (const Finding& f : failed)
    err << "inswb: warning: --force overrides the failed input check " << f.check << ": " << f.message << '\n';
  return {{"status", "overridden"}, {"findings", findings}};
}

InspectOptions unit_check_options(const ResolvedInput& in, const std::optional<Geodetic>& site) {
  InspectOptions o;
  o.site = site;
  o.profile = in.profile;
  return o;
}

}  // namespace

nlohmann::json check_input_units(const ImuLog& log, const InputArgs& a, const ResolvedInput& in,
                                 const std::optional<Geodetic>& site, std::ostream& err) {
  for (const std::string& note : log.notes) err << "inswb: warning: " << log.source << ": " << note << '\n';
  return unit_check_outcome(unit_check_findings(log, unit_check_options(in, site)), log.source, a, err);
}

nlohmann::json check_input_units(const LogView& view, const std::string& source, const InputArgs& a,
                                 const ResolvedInput& in, const std::optional<Geodetic>& site, std::ostream& err) {
  return unit_check_outcome(unit_check_findings(view, std::nullopt, unit_check_options(in, site)), source, a, err);
}

std::unique_ptr<MappedBinaryLog> map_if_plain(const InputArgs& a, const ResolvedInput& in) {
  if (is_stream_source(a.log)) return nullptr;
  const LogFormat format = in.read.format ? *in.read.format : guess_format(a.log, in.read);
  const bool identity_axes = !in.read.C_s_b || in.read.C_s_b->isIdentity();
  if (format != LogFormat::kBinary || !identity_axes || in.read.start_s || in.read.end_s || in.read.start_gps_s ||
      in.read.end_gps_s || !in.read.topic.empty() || !in.read.temp_topic.empty() || in.read.novatel_imu ||
      in.read.time_unit)
    return nullptr;
  auto mapped = std::make_unique<MappedBinaryLog>(a.log);
  if (mapped->view().gyro_signal == Signal::kCounts || mapped->view().accel_signal == Signal::kCounts) return nullptr;
  return mapped;
}

void refuse_output_onto_input(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    const bool same = std::filesystem::exists(output, ec)
                          ? std::filesystem::equivalent(output, in, ec)
                          : std::filesystem::weakly_canonical(output, ec) == std::filesystem::weakly_canonical(in, ec);
    if (same)
      throw InputError(output.string(), 0, 0,
                       "the output would replace the input " + in.string() + ": choose another output path");
  }
}

void refuse_output_inside_bag(const std::filesystem::path& output, const std::filesystem::path& log) {
  std::error_code ec;
  if (output.empty() || !std::filesystem::is_directory(log, ec)) return;
  const auto bag = std::filesystem::weakly_canonical(log, ec).generic_string() + "/";
  const auto out = std::filesystem::weakly_canonical(output, ec).generic_string() + "/";
  if (out.rfind(bag, 0) == 0)
    throw InputError(
        output.string(), 0, 0,
        "the output would be inside the input bag folder " + log.string() + ": choose another output path");
}

ResolvedInput resolve_input(const InputArgs& a) {
  ResolvedInput r;
  r.read = resolve_read_options(a.options, nullptr);  // a bad word is named before a bad profile
  if (a.profile.empty()) return r;
  r.profile = load_profile(a.profile);
  r.read = resolve_read_options(a.options, &*r.profile);
  return r;
}

std::optional<Geodetic> resolve_site(const SiteArgs& s) {
  const std::optional<Geodetic> given = site_of(s.coordinates);  // named before the file is read
  if (s.site_from.empty()) return given;
  if (!s.fix) s.fix = std::make_shared<const SiteFix>(read_site_fix(s.site_from));
  return reconcile_site(s.coordinates, *s.fix);
}

Geodetic require_site(const SiteArgs& s, const ImuLog& log, const std::string& why) {
  if (const std::optional<Geodetic> g = resolve_site(s)) return *g;
  if (log.site) return *log.site;
  throw InputError(why + " (or --site-from the receiver's BESTPOS/GGA file)");
}

nlohmann::json input_options_json(const InputArgs& a, const SiteArgs& s) {
  nlohmann::json j = {{"log", a.log}};
  auto put = [&](const char* k, const std::string& v) {
    if (!v.empty()) j[k] = v;
  };
  auto put_num = [&](const char* k, const std::optional<double>& v) {
    if (v) j[k] = *v;
  };
  const InputOptions& o = a.options;
  put("format", o.format);
  put("columns", o.columns);
  put("gyro_unit", o.gyro_unit);
  put("accel_unit", o.accel_unit);
  put("time_unit", o.time_unit);
  put("profile", a.profile);
  put_num("rate_hz", o.rate_hz);
  put_num("start_s", o.start_s);
  put_num("end_s", o.end_s);
  put_num("lat_deg", s.coordinates.lat_deg);
  put_num("lon_deg", s.coordinates.lon_deg);
  put_num("height_m", s.coordinates.height_m);
  put("site_from", s.site_from);
  put("topic", o.topic);
  put("temp_topic", o.temp_topic);
  put("imu_type", o.imu_type);
  put_num("start_gps_s", o.start_gps_s);
  put_num("end_gps_s", o.end_gps_s);
  if (s.fix) {
    const SiteFix& f = *s.fix;
    j["site_from_fix"] = {{"records", f.kind},
                          {"fixes", f.fixes},
                          {"without_solution", f.without_solution},
                          {"lat_deg", units::rad_to_deg(f.position.lat_rad)},
                          {"lon_deg", units::rad_to_deg(f.position.lon_rad)},
                          {"height_m", f.position.h_m},
                          {"horizontal_spread_m", f.horizontal_spread_m},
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
