#include <algorithm>
#include <ctime>
#include <fstream>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/units.hpp>
#include <memory>

namespace inswb::app {
namespace {
using nlohmann::json;

json euler_deg(const Eigen::Matrix3d& C) {
  const EulerZyx e = euler_from_C_b_n(C);
  return {{"roll_deg", units::rad_to_deg(e.roll_rad)},
          {"pitch_deg", units::rad_to_deg(e.pitch_rad)},
          {"yaw_deg", units::rad_to_deg(wrap_two_pi(e.yaw_rad))}};
}

json triad_model(const TriadModel& m) {
  return {{"bias", json_vec(m.bias)},
          {"scale_factor", json_vec(m.scale_factor)},
          {"misalignment_rad", json_mat(m.misalignment)},
          {"sensitivity_counts_per_si", m.sensitivity},
          {"correction_matrix", json_mat(m.correction_matrix())}};
}

json triad_noise(const TriadNoise& n, bool gyro) {
  return {
      {"white", n.white},
      {"bias_instability", n.bias_instability},
      {"flicker_band_s", {n.flicker_tau_min_s, n.flicker_tau_max_s}},
      {"random_walk", n.random_walk},
      {"quantization", n.quantization},
      {"units", gyro ? "white rad/s/sqrt(Hz), bias_instability rad/s, random_walk rad/s^2/sqrt(Hz), quantization rad"
                     : "white m/s^2/sqrt(Hz), bias_instability m/s^2, random_walk m/s^3/sqrt(Hz), quantization m/s"}};
}

// The thermal model's parameters (docs/simulator.md "Temperature"); coefficient k of a list
// multiplies (T − t_ref)^k, k from 0 (always zero: the value at t_ref is `errors`).
json triad_thermal(const TriadThermal& t, bool gyro) {
  json bias = json::array(), scale = json::array(), mis = json::array();
  for (const auto& c : t.polynomial.bias) bias.push_back(json_vec(c));
  for (const auto& c : t.polynomial.scale_factor) scale.push_back(json_vec(c));
  for (const auto& c : t.polynomial.misalignment) mis.push_back(json_mat(c));
  const std::string u = gyro ? "rad/s" : "m/s^2";
  return {{"t_ref_degC", t.polynomial.t_ref_degC},
          {"bias", bias},
          {"scale_factor", scale},
          {"misalignment_rad", mis},
          {"hysteresis", json_vec(t.hysteresis)},
          {"gradient", json_vec(t.gradient)},
          {"warmup", json_vec(t.warmup)},
          {"warmup_tau_s", t.warmup_tau_s},
          {"units", "bias[k] " + u + "/degC^k, scale_factor[k] 1/degC^k, misalignment_rad[k] rad/degC^k; hysteresis " +
                        u + " (full width: +h/2 after warming, -h/2 after cooling), gradient " + u +
                        " per degC/s, warmup " + u + "; counts instead of " + u + " for counts output"}};
}

json thermal_json(const SimulationConfig& c, const ImuLog& log) {
  const TemperatureProfile& p = *c.temperature;
  json segments = json::array();
  for (const auto& s : p.segments) {
    if (s.kind == TemperatureSegment::Kind::kHold)
      segments.push_back({{"kind", "hold"}, {"duration_s", s.duration_s}});
    else
      segments.push_back({{"kind", "ramp"}, {"target_degC", s.target_degC}, {"rate_degC_s", s.rate_degC_s}});
  }
  const auto [lo, hi] = std::minmax_element(log.temp_degC.begin(), log.temp_degC.end());
  return {{"model",
           "parameter(T) = errors + sum_k c_k (T - t_ref)^k at the unit's temperature T; bias also + "
           "hysteresis/2 after warming (-hysteresis/2 after cooling, 0 before the first ramp) + gradient dT/dt + "
           "warmup exp(-t/warmup_tau_s), t from the log's start"},
          {"profile",
           {{"start_degC", p.start_degC},
            {"lag_s", p.lag_s},
            {"resolution_degC", p.resolution_degC},
            {"segments", segments}}},
          {"range_degC", log.temp_degC.empty() ? json(nullptr) : json::array({*lo, *hi})},
          {"gyro", triad_thermal(c.gyro_thermal, true)},
          {"accel", triad_thermal(c.accel_thermal, false)}};
}

const char* kind_name(MotionSegment::Kind k) {
  switch (k) {
    case MotionSegment::Kind::kHold:
      return "hold";
    case MotionSegment::Kind::kRotate:
      return "rotate";
    case MotionSegment::Kind::kSpin:
      return "spin";
  }
  return "?";
}

// inspect.json's temperature_degC (and temperature_accel_degC): settled_after_s is null when the
// log does not end settled.
json temperature_json(const TemperatureSummary& T) {
  return {{"min", T.min_degC},
          {"max", T.max_degC},
          {"first", T.first_degC},
          {"last", T.last_degC},
          {"mean_rate_per_s", T.mean_rate_degC_s},
          {"max_abs_rate_per_s_over_60s", T.max_abs_rate_degC_s},
          {"settled", T.settled},
          {"settled_after_s", T.settled_after_s ? json(*T.settled_after_s) : json(nullptr)}};
}

}  // namespace

const char* version() { return INSWB_VERSION; }

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&t, &utc);  // not std::gmtime: its one static tm is shared by every thread
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return b;
}

json json_vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json json_mat(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return rows;
}

std::string provenance_comment_lines(const json& prov, const std::string& title) {
  std::string header = std::string("# inswb ") + version() + " " + title + "\n";
  for (const auto& f : prov.at("inputs"))
    header += "# input " + f.at("path").get<std::string>() + " sha256 " +
              (f.at("sha256").is_string() ? f.at("sha256").get<std::string>() : std::string("(stream, not hashed)")) +
              "\n";
  return header;
}

json provenance(const std::string& command, const std::vector<std::filesystem::path>& inputs, const json& options,
                const std::map<std::filesystem::path, std::string>& digests) {
  json in = json::array();
  for (const auto& p : inputs) {
    if (is_stream_source(p)) {  // read once, as a stream: there is nothing left to hash
      in.push_back({{"path", p == "-" ? "(standard input)" : p.string()},
                    {"sha256", nullptr},
                    {"note", "a stream, read once: not hashed"}});
    } else {
      const auto known = digests.find(p);
      in.push_back({{"path", p.string()}, {"sha256", known != digests.end() ? known->second : sha256_file(p)}});
    }
  }
  return {{"inswb_version", version()}, {"command", command}, {"inputs", in}, {"options", options}};
}

json to_json(const InspectReport& r, const ImuLog& log) {
  json findings = json::array();
  for (const auto& f : r.findings)
    findings.push_back({{"check", f.check}, {"verdict", verdict_name(f.verdict)}, {"message", f.message}});
  json channels = json::array();
  for (const auto& c : r.channels)
    channels.push_back({{"channel", channel_name(c.channel)},
                        {"min", c.min},
                        {"max", c.max},
                        {"mean", c.mean},
                        {"std", c.std},
                        {"saturated", c.saturated},
                        {"longest_flat_s", c.longest_flat_s}});
  json gaps = json::array();
  for (const auto& g : r.gaps) gaps.push_back({{"t_s", g.t_s}, {"length_s", g.length_s}, {"index", g.index}});
  json stretches = json::array();
  for (const auto& s : r.stretches)
    stretches.push_back({{"t_begin_s", s.t_begin_s}, {"t_end_s", s.t_end_s}, {"moving", s.moving}});
  json j = {
      {"schema_version", 1},
      {"n_samples", r.n_samples},
      {"rate_hz", r.rate_hz},
      {"duration_s", r.duration_s},
      {"signals", {{"gyro", signal_name(log.gyro_signal)}, {"accel", signal_name(log.accel_signal)}}},
      {"dt_s",
       {{"median", r.dt.median_s},
        {"mean", r.dt.mean_s},
        {"min", r.dt.min_s},
        {"max", r.dt.max_s},
        {"std", r.dt.std_s}}},
      {"dt_histogram",
       {{"edges_s", r.histogram.edges_s}, {"counts", r.histogram.counts}, {"above_last_edge", r.histogram.above}}},
      {"gaps", gaps},
      {"time_not_increasing", r.time_not_increasing},
      {"time_duplicated", r.time_duplicated},
      {"non_finite", r.non_finite},
      {"bad_checksum", r.bad_checksum},
      {"device_flagged", r.device_flagged},
      {"device", log.device},
      {"reader_notes", log.notes},
      {"time_base", time_base_name(log.time_base)},
      {"channels", channels},
      {"stretches", stretches},
      {"static_fraction", r.static_fraction},
      {"rest",
       {{"available", r.rest.available},
        {"f_mps2", r.rest.f_mps2},
        {"g_mps2", r.rest.g_mps2},
        {"omega_rad_s", r.rest.omega_rad_s},
        {"omega_band_rad_s", {r.rest.omega_lo_rad_s, r.rest.omega_hi_rad_s}},
        {"static_stretch_s", r.rest.duration_s},
        {"site_assumed", r.rest.site_assumed}}},
      {"findings", findings},
      {"ok", !r.has_failures()}};
  if (r.stamp_lag)
    j["stamp_lag_s"] = {{"median", r.stamp_lag->median_s},
                        {"min", r.stamp_lag->min_s},
                        {"max", r.stamp_lag->max_s},
                        {"p99", r.stamp_lag->p99_s},
                        {"samples", r.stamp_lag->samples}};
  if (r.temperature) j["temperature_degC"] = temperature_json(*r.temperature);
  if (r.temperature_accel) j["temperature_accel_degC"] = temperature_json(*r.temperature_accel);
  return j;
}

json truth_json(const SimulationConfig& c, const TruthLabels& s, const Simulation& sim) {
  const SiteReference& ref = sim.truth.reference;
  json segments = json::array();
  for (const auto& seg : sim.truth.segments) {
    json j = {{"kind", kind_name(seg.kind)},
              {"t_begin_s", seg.t_begin_s},
              {"t_end_s", seg.t_end_s},
              {"C_b_n_begin", json_mat(seg.C_b_n_begin)},
              {"C_b_n_end", json_mat(seg.C_b_n_end)},
              {"attitude_begin", euler_deg(seg.C_b_n_begin)},
              {"angle_rad", seg.angle_rad},
              {"axis_n", json_vec(seg.axis_n)}};
    if (seg.kind == MotionSegment::Kind::kHold) {  // what an error-free IMU senses there
      j["f_ib_b_true"] = json_vec(static_f_ib_b(seg.C_b_n_begin, ref));
      j["omega_ib_b_true"] = json_vec(static_omega_ib_b(seg.C_b_n_begin, ref));
    }
    segments.push_back(j);
  }
  json outliers_per_channel = json::object();
  for (int ch = 0; ch < kChannelCount; ++ch)
    outliers_per_channel[channel_name(static_cast<Channel>(ch))] = sim.truth.outliers_per_channel[ch];
  json truth = {
      {"schema_version", 1},
      {"kind", s.kind},
      {"seed", c.seed},
      {"rate_hz", c.rate_hz},
      {"t0_s", static_cast<double>(c.t0_ns) * 1e-9},
      {"n_samples", sim.truth.n_samples},
      {"initial_attitude", {{"C_b_n", json_mat(c.motion.C_b_n0)}, {"euler", euler_deg(c.motion.C_b_n0)}}},
      {"duration_s", static_cast<double>(sim.truth.n_samples) / c.rate_hz},
      {"site",
       {{"lat_deg", units::rad_to_deg(c.site.lat_rad)},
        {"lon_deg", units::rad_to_deg(c.site.lon_rad)},
        {"h_m", c.site.h_m}}},
      {"reference",
       {{"g_n_mps2", json_vec(ref.g_n)}, {"g_mps2", ref.g_mps2}, {"omega_ie_n_rad_s", json_vec(ref.omega_ie_n)}}},
      {"output",
       {{"file", s.file},
        {"format", format_name(s.format)},
        {"gyro", signal_name(c.gyro_output)},
        {"accel", signal_name(c.accel_output)}}},
      {"errors",
       {{"model", "u = N (I + S)(I + M) x + b + w; x = K (u - b), K = correction_matrix"},
        {"gyro", triad_model(c.errors.gyro)},
        {"accel", triad_model(c.errors.accel)}}},
      {"noise", {{"gyro", triad_noise(c.gyro_noise, true)}, {"accel", triad_noise(c.accel_noise, false)}}},
      {"turn_on_bias",
       {{"gyro_rad_s", json_vec(sim.truth.turn_on_gyro)},
        {"accel_mps2", json_vec(sim.truth.turn_on_accel)},
        {"gyro_sigma_rad_s", c.gyro_noise.turn_on},
        {"accel_sigma_mps2", c.accel_noise.turn_on}}},
      {"vibration",
       {{"fundamental_hz", c.vibration.fundamental_hz},
        {"harmonics", c.vibration.harmonics},
        {"gyro_amplitude_rad_s", json_vec(c.vibration.gyro_amplitude)},
        {"accel_amplitude_mps2", json_vec(c.vibration.accel_amplitude)}}},
      {"outliers",
       {{"probability", c.outliers.probability},
        {"gyro_amplitude_rad_s", c.outliers.gyro_amplitude},
        {"accel_amplitude_mps2", c.outliers.accel_amplitude},
        {"per_channel", outliers_per_channel},
        {"samples", sim.truth.outlier_samples}}},
      {"segments", segments}};
  if (c.temperature) truth["thermal"] = thermal_json(c, sim.log);  // the log has a temperature channel
  return truth;
}

json read_json_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string(), 0, 0, "is a folder, not a file");
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, 0, "cannot open for reading");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string(), 0, 0, std::string("not valid JSON: ") + e.what());
  }
}

std::string dump_json(const json& j) { return j.dump(2, ' ', false, json::error_handler_t::replace); }

void dump_json(std::ostream& out, const json& j, unsigned current_indent) {
  // json::dump's own serializer, given a stream adapter instead of a string (nlohmann's operator<<
  // does the same, but throws on bytes that are not UTF-8 where dump_json replaces them).
  nlohmann::detail::serializer<json> s(nlohmann::detail::output_adapter<char>(out), ' ',
                                       json::error_handler_t::replace);
  s.dump(j, true, false, 2, current_indent);
}

void write_json(const std::filesystem::path& path, const json& j) {
  AtomicFile f(path);
  f.stream() << dump_json(j) << '\n';
  f.commit();
}

}  // namespace inswb::app
