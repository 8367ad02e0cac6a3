// Static/moving detection and the unit checks at rest (docs/inspect.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/devices/grade.hpp>
#include <inswb/devices/units.hpp>

#include "inspect_parts.hpp"

namespace inswb::detail {
namespace {

struct Window {
  std::size_t begin = 0, end = 0;
  Eigen::Vector3d mean_g = Eigen::Vector3d::Zero(), mean_a = Eigen::Vector3d::Zero();
  double std_g = 0.0, std_a = 0.0;
  bool moving = false;
};

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[320];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Rates in SI where the scale is known: increments per interval, counts through the profile.
// Computed sample by sample from the view (as to_rates and the nominal scale would give them):
// a 24 h log is 2.9 GB, and no copy of it is made.
struct SiTriads {
  const LogView* view = nullptr;
  double dt_first = 1.0;  // the first increment's interval: the median one
  std::array<double, kChannelCount> offset{}, scale{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  bool gyro_si = true, accel_si = true;
  bool gyro_whole = false, accel_whole = false;  // every value a whole number: raw counts
  Signal gyro_signal = Signal::kRate, accel_signal = Signal::kRate;

  bool has(int c) const { return view->channel[c] != nullptr; }
  double at(int c, std::size_t k) const {
    const double x = view->channel[c][k];
    if ((c < 3 ? gyro_signal : accel_signal) == Signal::kIncrement)
      return x / (k == 0 ? dt_first : static_cast<double>(view->t_ns[k] - view->t_ns[k - 1]) * 1e-9);
    return (x - offset[c]) / scale[c];
  }
};

bool whole_numbers(const LogView& log, int first) {
  bool any = false;
  for (int c = first; c < first + 3; ++c) {
    const double* v = log.channel[c];
    if (!v) continue;
    for (std::size_t k = 0; k < log.size; ++k) {
      const double x = v[k];
      if (std::isfinite(x) && x != std::floor(x)) return false;
      any = any || x != 0.0;
    }
  }
  return any;
}

SiTriads si_rates(const LogView& log, const InspectOptions& o) {
  SiTriads out;
  out.view = &log;
  if (log.gyro_signal == Signal::kIncrement || log.accel_signal == Signal::kIncrement)
    out.dt_first = median_dt_s(log.t_ns, log.size);
  out.gyro_whole = log.gyro_signal != Signal::kCounts && whole_numbers(log, 0);
  out.accel_whole = log.accel_signal != Signal::kCounts && whole_numbers(log, 3);
  out.gyro_signal = log.gyro_signal;
  out.accel_signal = log.accel_signal;
  for (int triad = 0; triad < 2; ++triad) {
    const Signal s = triad == 0 ? log.gyro_signal : log.accel_signal;
    bool& si = triad == 0 ? out.gyro_si : out.accel_si;
    if (s != Signal::kCounts) continue;
    if (!o.profile) {
      si = false;
      continue;
    }
    const TriadNominal& nom = triad == 0 ? o.profile->gyro : o.profile->accel;
    const Eigen::Vector3d offset_b = o.profile->C_s_b * nom.offset_counts;  // readers remapped the axes
    for (int a = 0; a < 3; ++a) {
      out.offset[3 * triad + a] = offset_b[a];
      out.scale[3 * triad + a] = nom.sensitivity;
    }
  }
  return out;
}

std::vector<Window> windows_of(const CheckedLog& log, const SiTriads& d, std::size_t width) {
  constexpr std::size_t kDropEvery = std::size_t{1} << 21;  // samples: a mapped log keeps ~16 MB an array resident
  const std::size_t n = log.view.size;
  std::vector<Window> w;
  std::vector<double> x(width);
  std::size_t dropped = 0;
  for (std::size_t b = 0; b + width <= n; b += width) {
    Window win;
    win.begin = b;
    win.end = b + width;
    for (int triad = 0; triad < 2; ++triad) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      double var = 0.0;
      for (int a = 0; a < 3; ++a) {
        const int c = 3 * triad + a;
        if (!d.has(c)) continue;
        double s = 0.0, s2 = 0.0;
        for (std::size_t k = 0; k < width; ++k) s += x[k] = d.at(c, b + k);
        const double m = s / width;
        for (std::size_t k = 0; k < width; ++k) s2 += (x[k] - m) * (x[k] - m);
        mean[a] = m;
        var += s2 / width;
      }
      (triad == 0 ? win.mean_g : win.mean_a) = mean;
      (triad == 0 ? win.std_g : win.std_a) = std::sqrt(var);
    }
    w.push_back(win);
    if (b + width >= dropped + kDropEvery) {
      log.done_with(dropped, b);  // the later windows read from b + width − 1 on
      dropped = b;
    }
  }
  log.done_with(dropped, n);
  return w;
}

void classify(std::vector<Window>& w, const InspectOptions& o, const SiTriads& d) {
  std::vector<double> sg, sa;
  for (const auto& x : w) {
    sg.push_back(x.std_g);
    sa.push_back(x.std_a);
  }
  // Floors keep noise-free or coarsely quantized data from calling every wiggle motion.
  const double floor_g = d.gyro_si ? 1e-5 : 0.5, floor_a = d.accel_si ? 1e-4 : 0.5;
  const double lim_g = std::max(o.motion_factor * percentile(sg, 0.1), floor_g);
  const double lim_a = std::max(o.motion_factor * percentile(sa, 0.1), floor_a);
  // The rate level of the quietest windows; a constant-rate plateau differs from it.
  const double quiet = percentile(sg, 0.1);
  Eigen::Vector3d rest_g = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    std::vector<double> m;
    for (const auto& x : w)
      if (x.std_g <= quiet) m.push_back(x.mean_g[a]);
    rest_g[a] = percentile(m, 0.5);
  }
  const double shift_lim = std::max(lim_g, d.gyro_si ? units::deg_s_to_rad_s(0.5) : 0.5);
  for (auto& x : w) x.moving = x.std_g > lim_g || x.std_a > lim_a || (x.mean_g - rest_g).norm() > shift_lim;
}

// The gyro bias bound at rest: 3σ of the profile's turn-on bias, else the grade's datasheet limit.
double gyro_bias_bound(const InspectOptions& o) {
  const double worst = grade_figures(Grade::kConsumer).gyro_bias_limit;
  if (!o.profile) return worst;
  const NoiseSpec& s = o.profile->spec;
  if (s.gyro_bias_repeatability > 0.0) return 3.0 * s.gyro_bias_repeatability + 3.0 * s.gyro_bias_instability;
  return o.profile->grade ? grade_figures(*o.profile->grade).gyro_bias_limit : worst;
}

// Relative tolerance of |f| = g at rest: 3σ of the turn-on bias (or the grade's limit) plus 3 %
// of scale factor; raw counts add 10 % for the nominal sensitivity. Unit mix-ups are factors of
// 9.8, 1000, or the sample rate, far outside any of these.
double accel_tolerance(const InspectOptions& o, double g) {
  if (!o.profile) return grade_figures(Grade::kConsumer).accel_bias_limit_rel;
  double bias = 3.0 * o.profile->spec.accel_bias_repeatability / g;
  if (o.profile->spec.accel_bias_repeatability == 0.0)
    bias = grade_figures(o.profile->grade.value_or(Grade::kConsumer)).accel_bias_limit_rel;
  return 0.03 + bias + (o.profile->accel.output == Signal::kCounts ? 0.10 : 0.0);
}

struct Candidate {
  double factor;  // what the value becomes if the file meant the other unit
  const char* what;
};

Finding unit_verdict(const char* check, double value, double lo, double hi, const std::vector<Candidate>& cands,
                     const std::string& ok_text, const std::string& value_text, bool whole, const char* counts_hint,
                     bool profile_band) {
  if (value >= lo && value <= hi) return {check, Verdict::kPass, ok_text};
  // Unit mix-ups are factors of 57, 1000, 9.8 or the sample rate; with a device profile, a
  // smaller miss is a device outside its profile (a larger bias) or a log not quite at rest.
  // Without one the band is already the widest plausible, so there is no such margin.
  if (profile_band && value >= lo / 3.0 && value <= 3.0 * hi)
    return {check, Verdict::kWarn,
            value_text +
                ": outside the plausible band but within a factor 3 of it: a bias beyond the "
                "profile's, or not at rest (not a unit mix-up)"};
  if (whole)
    return {check, Verdict::kFail,
            value_text + ": every value is a whole number, so these look like raw counts read as SI (" + counts_hint +
                " and a --profile with the sensitivity)"};
  std::string explained;
  for (const auto& c : cands) {  // every explanation that fits, the most likely first
    const double v = value * c.factor;
    if (v >= lo && v <= hi) explained += (explained.empty() ? "" : "; or ") + std::string(c.what);
  }
  if (!explained.empty()) return {check, Verdict::kFail, value_text + ": " + explained};
  return {check, Verdict::kFail,
          value_text + ": implausible at rest for this device (wrong unit or scale, or not at rest)"};
}

void accel_check(const InspectOptions& o, const SiTriads& d, double dt, InspectReport& r) {
  RestSummary& rest = r.rest;
  if (!d.accel_si) {
    r.findings.push_back(
        {"accel_units", Verdict::kSkipped, "raw counts without a --profile: the nominal scale is unknown"});
    return;
  }
  const double ratio = rest.f_mps2 / rest.g_mps2;
  const double tol = accel_tolerance(o, rest.g_mps2);
  const double g0 = units::kStandardGravity;
  std::vector<Candidate> cands;
  if (d.accel_signal == Signal::kIncrement)
    cands.push_back({dt, "looks like rates read as increments (use --accel-unit m/s^2)"});
  cands.insert(cands.end(), {{g0, "looks like g read as m/s^2 (use --accel-unit g)"},
                             {g0 * 1e-3, "looks like mg read as m/s^2 (use --accel-unit mg)"},
                             {1.0 / g0, "looks like m/s^2 read as g (use --accel-unit m/s^2)"}});
  if (d.accel_signal == Signal::kRate)
    cands.push_back({1.0 / dt, "looks like per-sample increments read as rates (use --accel-unit m/s)"});
  const std::string value_text =
      fmt("|f| at rest is %.6g m/s^2 against local gravity %.6g m/s^2 (ratio %.4g)", rest.f_mps2, rest.g_mps2, ratio);
  Finding f =
      unit_verdict("accel_units", ratio, 1.0 - tol, 1.0 + tol, cands, value_text + fmt(", within %.0f %%", 100 * tol),
                   value_text, d.accel_whole, "use --accel-unit counts", o.profile.has_value());
  if (f.verdict == Verdict::kFail && ratio > 20.0 && f.message.find("look") == std::string::npos)
    f.message += "; large values suggest raw counts read as SI (use --accel-unit counts and a --profile)";
  if (rest.site_assumed) f.message += " [site unknown: 45 deg N assumed; give --lat/--height]";
  r.findings.push_back(f);
}

void gyro_check(const InspectOptions& o, const SiTriads& d, double dt, InspectReport& r) {
  RestSummary& rest = r.rest;
  if (!d.gyro_si) {
    r.findings.push_back(
        {"gyro_units", Verdict::kSkipped, "raw counts without a --profile: the nominal scale is unknown"});
    return;
  }
  const double W = earth_rate_rad_s();
  const double arw = o.profile ? o.profile->spec.gyro_arw : 0.0;
  const double noise = 3.0 * arw / std::sqrt(std::max(rest.duration_s, 1e-3));
  const double b = gyro_bias_bound(o);
  rest.omega_lo_rad_s = std::max(0.0, W - b - noise);
  rest.omega_hi_rad_s = W + b + noise;
  std::vector<Candidate> cands;
  if (d.gyro_signal == Signal::kIncrement)
    cands.push_back({dt, "looks like rates read as increments (use --gyro-unit rad/s)"});
  cands.insert(cands.end(), {{units::kDegToRad, "looks like deg/s read as rad/s (use --gyro-unit deg/s)"},
                             {units::kRadToDeg, "looks like rad/s read as deg/s (use --gyro-unit rad/s)"},
                             {units::deg_h_to_rad_s(1.0), "looks like deg/h read as rad/s (use --gyro-unit deg/h)"}});
  if (d.gyro_signal == Signal::kRate)
    cands.push_back({1.0 / dt, "looks like per-sample increments read as rates (use --gyro-unit rad)"});
  const double to_deg_h = units::rad_s_to_deg_h(1.0);
  const std::string value_text =
      fmt("|omega| at rest is %.4g deg/h (%.4g rad/s)", rest.omega_rad_s * to_deg_h, rest.omega_rad_s);
  const std::string band = fmt("; plausible band [%.4g, %.4g] deg/h = Earth rate %.4g deg/h -/+ bias bound",
                               rest.omega_lo_rad_s * to_deg_h, rest.omega_hi_rad_s * to_deg_h, W * to_deg_h);
  Finding f =
      unit_verdict("gyro_units", rest.omega_rad_s, rest.omega_lo_rad_s, rest.omega_hi_rad_s, cands, value_text + band,
                   value_text + band, d.gyro_whole, "use --gyro-unit counts", o.profile.has_value());
  if (!o.profile) f.message += " [no --profile: only a loose upper bound is checked]";
  r.findings.push_back(f);
}

}  // namespace

void check_rest(const CheckedLog& log, const InspectOptions& o, double dt, InspectReport& r) {
  const SiTriads d = si_rates(log.view, o);
  const auto width = static_cast<std::size_t>(std::max(10.0, std::round(o.window_s / dt)));
  std::vector<Window> w = windows_of(log, d, width);
  if (w.size() < 2) {
    r.findings.push_back({"motion", Verdict::kSkipped, fmt("log shorter than two %.3g s windows", o.window_s)});
    return;
  }
  classify(w, o, d);
  // Differences in integer nanoseconds first: a Unix or GPS epoch as a double keeps only ~0.2 µs.
  const std::int64_t* t = log.view.t_ns;
  auto t_of = [&](std::size_t k) { return static_cast<double>(t[std::min(k, log.view.size - 1)] - t[0]) * 1e-9; };
  std::size_t n_static = 0, best_b = 0, best_e = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    n_static += !w[i].moving;
    if (r.stretches.empty() || r.stretches.back().moving != w[i].moving) {
      r.stretches.push_back({t_of(w[i].begin), t_of(w[i].end), w[i].moving});
    } else {
      r.stretches.back().t_end_s = t_of(w[i].end);
    }
  }
  // The longest static stretch, in windows.
  for (std::size_t i = 0; i < w.size();) {
    std::size_t j = i;
    while (j < w.size() && w[j].moving == w[i].moving) ++j;
    if (!w[i].moving && (j - i) > (best_e - best_b)) {
      best_b = i;
      best_e = j;
    }
    i = j;
  }
  r.static_fraction = static_cast<double>(n_static) / static_cast<double>(w.size());
  std::size_t n_moving_stretches = 0;
  for (const auto& s : r.stretches) n_moving_stretches += s.moving;
  r.findings.push_back(
      {"motion", Verdict::kPass,
       fmt("static %.1f %% of the time; %.0f moving stretches; longest rest %.4g s", 100.0 * r.static_fraction,
           double(n_moving_stretches), double(best_e - best_b) * width * dt)});
  if (n_static == 0) {
    r.findings.push_back({"units", Verdict::kSkipped, "no static stretch: the magnitudes at rest cannot be checked"});
    return;
  }
  RestSummary& rest = r.rest;
  rest.available = true;
  const Geodetic site = o.site ? *o.site : log.site.value_or(Geodetic{units::deg_to_rad(45.0), 0.0, 0.0});
  rest.site_assumed = !o.site && !log.site;
  rest.g_mps2 = site_reference(site).g_mps2;
  std::vector<double> f_norms;
  for (const auto& x : w)
    if (!x.moving) f_norms.push_back(x.mean_a.norm());
  if (log.has_accel()) {
    rest.f_mps2 = percentile(f_norms, 0.5);
    accel_check(o, d, dt, r);
  } else {
    r.findings.push_back({"accel_units", Verdict::kSkipped, "the log has no complete accelerometer triad"});
  }
  if (log.has_gyro()) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = best_b; i < best_e; ++i) mean += w[i].mean_g;
    rest.omega_rad_s = (mean / static_cast<double>(best_e - best_b)).norm();
    rest.duration_s = static_cast<double>((best_e - best_b) * width) * dt;
    gyro_check(o, d, dt, r);
  } else {
    r.findings.push_back({"gyro_units", Verdict::kSkipped, "the log has no complete gyro triad"});
  }
}

}  // namespace inswb::detail
