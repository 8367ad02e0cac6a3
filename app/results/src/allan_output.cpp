#include <algorithm>
#include <charconv>
#include <cstdio>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>

namespace inswb::app {
namespace {
using calib::Term;
using nlohmann::json;

bool is_gyro(Channel c) { return static_cast<int>(c) < 3; }

const char* si_unit(Term t, bool gyro) {
  static const char* kGyro[] = {"rad", "rad/s/sqrt(Hz)", "rad/s", "rad/s^2/sqrt(Hz)", "rad/s^2"};
  static const char* kAccel[] = {"m/s", "m/s^2/sqrt(Hz)", "m/s^2", "m/s^3/sqrt(Hz)", "m/s^3"};
  return gyro ? kGyro[t] : kAccel[t];
}

// A term in the units labs quote: deg/√h, deg/h, deg/h/√h, arcsec; (m/s)/√h, µg, µg/√h, m/s.
struct Edge {
  double factor;
  const char* unit;
};
Edge edge_unit(Term t, bool gyro) {
  using namespace units;
  if (gyro) {
    switch (t) {
      case calib::kQuantization:
        return {1.0 / kArcsecToRad, "arcsec"};
      case calib::kWhite:
        return {rad_s_rthz_to_deg_rth(1.0), "deg/rt-h"};
      case calib::kBiasInstability:
        return {rad_s_to_deg_h(1.0), "deg/h"};
      case calib::kRandomWalk:
        return {1.0 / deg_h_rth_to_rad_s2_rthz(1.0), "deg/h/rt-h"};
      default:
        return {rad_s_to_deg_h(1.0) * 3600.0, "deg/h^2"};
    }
  }
  switch (t) {
    case calib::kQuantization:
      return {1.0, "m/s"};
    case calib::kWhite:
      return {mps2_rthz_to_mps_rth(1.0), "(m/s)/rt-h"};
    case calib::kBiasInstability:
      return {mps2_to_ug(1.0), "ug"};
    case calib::kRandomWalk:
      return {mps2_to_ug(1.0) * 60.0, "ug/rt-h"};
    default:
      return {mps2_to_ug(1.0) * 3600.0, "ug/h"};
  }
}

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace

json noise_json(const calib::AllanResult& r, const std::vector<calib::SpecLine>& spec) {
  json axes = json::object();
  for (const auto& a : r.axes) {
    const bool gyro = is_gyro(a.channel);
    json tau = json::array(), dev = json::array(), lo = json::array(), hi = json::array(), clusters = json::array(),
         edf = json::array(), alpha = json::array();
    for (const auto& p : a.points) {
      tau.push_back(p.tau_s);
      dev.push_back(p.dev);
      lo.push_back(p.lo);
      hi.push_back(p.hi);
      clusters.push_back(p.terms);
      edf.push_back(p.edf);
      alpha.push_back(p.alpha);
    }
    json terms = json::object();
    for (int t = 0; t < calib::kTermCount; ++t) {
      const auto& e = a.fit.terms[t];
      terms[calib::term_name(static_cast<Term>(t))] = {{"value", e.value},
                                                       {"lo", e.lo},
                                                       {"hi", e.hi},
                                                       {"identifiable", e.identifiable},
                                                       {"unit", si_unit(static_cast<Term>(t), gyro)},
                                                       {"note", e.note}};
    }
    json read_offs = {{"tau_at_minimum_s", a.read_offs.tau_at_minimum_s},
                      {"minimum_is_interior", a.read_offs.minimum_is_interior}};
    if (a.read_offs.white) read_offs["white"] = *a.read_offs.white;
    if (a.read_offs.bias_instability) read_offs["bias_instability"] = *a.read_offs.bias_instability;
    if (a.read_offs.random_walk) read_offs["random_walk"] = *a.read_offs.random_walk;
    axes[calib::axis_name(a.channel)] = {
        {"unit", gyro ? "rad/s" : "m/s^2"},
        {"tau_s", tau},
        {"adev", dev},
        {"adev_lo", lo},
        {"adev_hi", hi},
        {"clusters", clusters},
        {"edf", edf},
        {"alpha", alpha},
        {"terms", terms},
        {"ieee_read_offs", read_offs},
        {"model_rejected", a.model_rejected},
        {"spectral_line_hz", a.spectral_line_hz ? json(*a.spectral_line_hz) : json(nullptr)},
        {"fit",
         {{"reduced_chi2", a.fit.reduced_chi2},
          {"converged", a.fit.converged},
          {"iterations", a.fit.iterations},
          {"solver", a.fit.solver}}}};
  }
  json spec_lines = json::array();
  for (const auto& s : spec)
    spec_lines.push_back({{"axis", s.axis},
                          {"term", calib::term_name(s.term)},
                          {"measured", s.measured},
                          {"measured_hi", s.measured_hi},
                          {"measured_lo", s.lo},
                          {"limit", s.limit},
                          {"margin", s.margin()},
                          {"pass", s.pass},
                          {"verdict", calib::spec_verdict_name(s.verdict)},
                          {"source", s.source},
                          {"identifiable", s.identifiable},
                          {"confidence", s.confidence}});
  json stretches = json::array();
  for (const auto& s : r.check.stretches) stretches.push_back({{"begin", s.begin}, {"end", s.end}});
  json check = {{"tau0_s", r.check.tau0_s},
                {"tau_min_s", r.check.tau_min_s},
                {"tau_max_s", r.check.tau_max_s},
                {"stretches", stretches},
                {"notes", r.check.notes}};
  json stuck = json::array();
  for (Channel c : r.check.stuck) stuck.push_back(calib::axis_name(c));
  check["stuck_channels"] = stuck;
  // Allan assumes a static log: inspect's static/moving test, and what it left out.
  json moving = json::array();
  for (const auto& m : r.check.motion.moving) moving.push_back({{"t_begin_s", m.t_begin_s}, {"t_end_s", m.t_end_s}});
  check["motion"] = {{"checked", r.check.motion.checked},
                     {"static_fraction", r.check.motion.static_fraction},
                     {"moving_stretches", r.check.motion.moving_stretches},
                     {"rest_s", r.check.motion.rest_s},
                     {"moving", moving}};
  if (r.check.warmup_end_s) check["warmup_end_s"] = *r.check.warmup_end_s;
  json j = {{"schema_version", 1},
            {"sample_rate_hz", r.sample_rate_hz},
            {"duration_s", r.check.duration_s},
            {"statistic", calib::statistic_name(r.statistic)},
            {"confidence", r.confidence},  // the two-sided level of every bound in the file
            {"axes", axes},
            {"data_check", check}};
  if (!spec.empty()) j["spec_check"] = spec_lines;
  return j;
}

double confidence_option(const std::string& word, const std::string& option) {
  double v = 0.0;
  const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
  const bool number = r.ec == std::errc() && r.ptr == word.data() + word.size();
  if (const auto level = number ? calib::confidence_level(v) : std::nullopt) return *level;
  throw InputError(option + " '" + word + "' is not one of: " + calib::confidence_levels_text() +
                   " (0.68 is the 1 sigma level, 0.682689492137086)");
}

namespace {

// A resolved term needs its value; one the log could not resolve enters through its bound.
NoiseTermRecord term_record(const json& terms, const char* name) {
  const json& t = terms.at(name);
  NoiseTermRecord r;
  r.identifiable = t.value("identifiable", true);
  r.value = t.at("value").get<double>();
  r.hi = r.identifiable ? t.value("hi", r.value) : t.at("hi").get<double>();
  r.lo = t.value("lo", r.value);
  r.unit = t.value("unit", std::string());
  return r;
}

// A level the file states must be one inswb writes; none stated is 1σ (the files before it could be chosen).
double level_of(const json& j, const std::filesystem::path& path, double absent) {
  if (!j.contains("confidence")) return absent;
  const double c = j.at("confidence").get<double>();
  if (!calib::is_confidence_level(c))
    throw InputError(path.string(), 0, 0,
                     "\"confidence\" is " + num(c) + ", not one of the levels inswb writes (" +
                         calib::confidence_levels_text() + ", 0.68 as 0.682689492137086)");
  return c;
}

SpecRecord spec_record(const json& s, const std::filesystem::path& path, double file_level) {
  return {s.value("axis", std::string()),   s.value("term", std::string()), s.value("verdict", std::string()),
          s.value("source", std::string()), s.value("measured", 0.0),       s.value("measured_lo", 0.0),
          s.value("measured_hi", 0.0),      s.value("limit", 0.0),          level_of(s, path, file_level)};
}

}  // namespace

NoiseRecord load_noise(const std::filesystem::path& path) {
  const json j = read_json_file(path);
  try {
    if (j.at("schema_version").get<int>() != 1) throw InputError(path.string(), 0, 0, "schema_version must be 1");
    NoiseRecord n;
    n.confidence = level_of(j, path, calib::kOneSigma);
    for (const auto& [axis, a] : j.at("axes").items()) {
      const json& terms = a.at("terms");
      n.axes.push_back({axis, term_record(terms, "white"), term_record(terms, "bias_instability")});
    }
    if (j.contains("spec_check"))
      for (const json& s : j.at("spec_check")) n.spec.push_back(spec_record(s, path, n.confidence));
    return n;
  } catch (const json::exception& e) {
    throw InputError(path.string(), 0, 0, std::string("not an inswb noise.json: ") + e.what());
  }
}

std::string allan_csv(const calib::AllanResult& r) {
  std::string s = "tau_s";
  for (const auto& a : r.axes) {
    const std::string n = calib::axis_name(a.channel);
    s += "," + n + "_adev," + n + "_lo," + n + "_hi";
  }
  s += '\n';
  // Axes share one τ grid, but an axis may lack a τ (a zero deviation there): its cells stay empty.
  const auto& ref = std::max_element(r.axes.begin(), r.axes.end(), [](const auto& x, const auto& y) {
                      return x.points.size() < y.points.size();
                    })->points;
  for (const auto& pt : ref) {
    s += num(pt.tau_s);
    for (const auto& a : r.axes) {
      const auto p =
          std::find_if(a.points.begin(), a.points.end(), [&](const calib::AllanPoint& q) { return q.m == pt.m; });
      s += p == a.points.end() ? std::string(",,,") : "," + num(p->dev) + "," + num(p->lo) + "," + num(p->hi);
    }
    s += '\n';
  }
  return s;
}

namespace {

// A YAML 1.1 float: PyYAML, which Kalibr reads its files with, takes 2e-05 for a string and 200 for
// an int, so the mantissa always carries its point (2.0e-05, 200.0).
std::string yaml_real(double v) {
  std::string t = num(v);
  if (t.find_first_of(".ni") != std::string::npos) return t;  // has a point, or inf/nan
  const std::size_t e = t.find_first_of("eE");
  return e == std::string::npos ? t + ".0" : t.insert(e, ".0");
}

}  // namespace

std::string kalibr_yaml(const calib::AllanResult& r) {
  const calib::FilterNoise n = calib::filter_noise(r);
  const auto num = yaml_real;
  const auto bound = [](bool b) { return std::string(b ? " (upper bound: not resolved by the log)" : ""); };
  std::string s =
      "# Kalibr IMU noise model written by inswb allan: continuous-time densities, the largest of the\n"
      "# three axes of each triad, for the sample rate below (" +
      num(r.sample_rate_hz) + " Hz).\n";
  if (n.accel.present) {
    s += "accelerometer_noise_density: " + num(n.accel.white) + "   # [m/s^2/sqrt(Hz)] white noise (VRW)" +
         bound(n.accel.white_bounded) + "\n";
    s += "accelerometer_random_walk: " + num(n.accel.random_walk) + "   # [m/s^3/sqrt(Hz)] rate random walk" +
         bound(n.accel.random_walk_bounded) + "\n";
  }
  if (n.gyro.present) {
    s += "gyroscope_noise_density: " + num(n.gyro.white) + "   # [rad/s/sqrt(Hz)] white noise (ARW)" +
         bound(n.gyro.white_bounded) + "\n";
    s += "gyroscope_random_walk: " + num(n.gyro.random_walk) + "   # [rad/s^2/sqrt(Hz)] rate random walk" +
         bound(n.gyro.random_walk_bounded) + "\n";
  }
  s += "update_rate: " + num(r.sample_rate_hz) + "   # [Hz]\n";
  return s;
}

void print_summary(std::ostream& out, const calib::AllanResult& r, const std::vector<calib::SpecLine>& spec) {
  const std::string level = calib::confidence_label(r.confidence);
  out << fmt("allan: %.6g Hz, %.6g s, ", r.sample_rate_hz, r.check.duration_s) << calib::statistic_name(r.statistic)
      << fmt(" from %.4g s to %.4g s", r.check.tau_min_s, r.check.tau_max_s) << "; bounds [lo, hi] at " << level
      << " confidence\n";
  const Term shown[] = {calib::kWhite, calib::kBiasInstability, calib::kRandomWalk, calib::kQuantization};
  out << "  axis     "
      << "white (ARW/VRW)                       bias instability                      rate random walk                 "
         "     quantization\n";
  for (const auto& a : r.axes) {
    const bool gyro = is_gyro(a.channel);
    out << "  " << calib::axis_name(a.channel) << (gyro ? "   " : "  ");
    for (Term t : shown) {
      const Edge u = edge_unit(t, gyro);
      // A rejected model leads with what the curve shows (calib::headline); the fit stays in noise.json.
      const calib::Headline h = calib::headline(a, t);
      std::string cell = h.identifiable
                             ? fmt("%.4g [%.3g, %.3g] ", h.value * u.factor, h.lo * u.factor, h.hi * u.factor)
                             : fmt("< %.3g (unresolved) ", h.hi * u.factor);
      if (a.model_rejected) cell = (h.identifiable ? "~" : "") + cell;
      cell += u.unit;
      cell.resize(std::max<std::size_t>(cell.size() + 2, 38), ' ');
      out << cell;
    }
    out << (a.model_rejected ? "  [model rejected: read off the curve]" : "") << '\n';
  }
  for (const auto& n : r.check.notes) out << "  note: " << n << '\n';
  if (spec.empty()) return;
  // The verdict rule at the level: PASS needs the upper bound within the limit (calib::spec_check).
  out << "  spec check at " << level << " confidence (spec sheet against the two-sided " << level
      << " bounds of the Allan result):\n";
  for (const auto& s : spec) {
    const Edge u = edge_unit(s.term, s.axis.rfind("gyro", 0) == 0);
    const std::string at = calib::confidence_label(s.confidence);
    out << "    " << calib::spec_verdict_name(s.verdict) << " " << s.axis << " " << calib::term_name(s.term) << " at "
        << at
        << fmt(": measured %.4g [%.3g, %.3g], limit %.4g ", s.measured * u.factor, s.lo * u.factor,
               s.measured_hi * u.factor, s.limit * u.factor)
        << u.unit << fmt(", margin %+.0f %%", 100.0 * s.margin()) << (s.identifiable ? "" : " (upper bound)")
        << (s.source == "IEEE 952 fit" ? "" : " [" + s.source + "]")
        << (s.identifiable && s.lo <= s.limit && s.limit <= s.measured_hi
                ? " (the limit lies within the " + at + " bounds)"
                : std::string())
        << '\n';
  }
}

}  // namespace inswb::app
