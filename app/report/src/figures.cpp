#include "figures.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <inswb/calib/noise_model.hpp>
#include <inswb/devices/units.hpp>
#include <map>
#include <optional>
#include <tuple>

#include "text.hpp"
#include "thermal_pages.hpp"

namespace inswb::report::detail {
namespace {

using calib::kFlickerFloor;
using nlohmann::json;
const std::array<unsigned char, 3> kGray{120, 120, 120}, kBlack{30, 30, 30}, kRed{200, 20, 20};

double term(const json& axis, const char* name) {
  const json& terms = axis.at("terms");
  if (!terms.contains(name)) return 0.0;  // an older noise.json without the term: not in the model
  const json& t = terms.at(name);
  return t.value("identifiable", false) ? t.value("value", 0.0) : 0.0;
}

// The IEEE 952 model σ²(τ) = 3Q²/τ² + N²/τ + (0.664 B)² + K²τ/3 + R²τ²/2 of the fitted terms.
double model(const json& axis, double tau) {
  const double Q = term(axis, "quantization"), N = term(axis, "white"), B = term(axis, "bias_instability"),
               K = term(axis, "random_walk"), R = term(axis, "rate_ramp");
  return std::sqrt(3 * Q * Q / (tau * tau) + N * N / tau + std::pow(kFlickerFloor * B, 2) + K * K * tau / 3 +
                   R * R * tau * tau / 2);
}

std::vector<double> scaled(const json& a, double k) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(x.is_number() ? x.get<double>() * k : NAN);  // null: a bound not determined there
  return v;
}

std::vector<double> scaled(const std::vector<double>& a, double k) {
  std::vector<double> v(a);
  for (double& x : v) x *= k;
  return v;
}

std::optional<double> spec_limit(const json& noise, const std::string& axis, const char* term_name) {
  if (!noise.contains("spec_check")) return std::nullopt;
  for (const auto& s : noise["spec_check"])
    if (s.value("axis", "") == axis && s.value("term", "") == term_name) return s.value("limit", 0.0);
  return std::nullopt;
}

Figure allan_figure(const json& noise, bool gyro, ChartRenderer& r, const std::filesystem::path& dir) {
  const double k = gyro ? kRadSToDegH : kMps2ToUg;
  ChartSpec c;
  c.title = gyro ? "Allan deviation, gyroscopes (paper Fig. 4)" : "Allan deviation, accelerometers (paper Fig. 5)";
  c.x_label = "averaging time τ [s]";
  c.y_label = gyro ? "Allan deviation σ(τ) [°/h]" : "Allan deviation σ(τ) [µg]";
  c.log_x = c.log_y = true;
  c.legend = ChartSpec::Legend::kBottomLeft;
  const char* triad = gyro ? "gyro_" : "accel_";
  int i = 0;
  double tau_lo = 1e300, tau_hi = 0;
  const json* first = nullptr;
  std::string first_name;
  for (const char* ax : {"x", "y", "z"}) {
    const std::string name = std::string(triad) + ax;
    if (!noise.at("axes").contains(name)) continue;
    const json& a = noise["axes"][name];
    const std::vector<double> tau = scaled(a.at("tau_s"), 1.0);
    tau_lo = std::min(tau_lo, tau.front());
    tau_hi = std::max(tau_hi, tau.back());
    c.series.push_back({name, tau, scaled(a.at("adev"), k), palette(i), 2.2});
    c.series.push_back(
        {i == 0 ? level_text(noise) + " bounds" : "", tau, scaled(a.at("adev_lo"), k), palette(i), 0.8, true});
    c.series.push_back({"", tau, scaled(a.at("adev_hi"), k), palette(i), 0.8, true});
    std::vector<double> fit;
    for (double t : tau) fit.push_back(model(a, t) * k);
    c.series.push_back({i == 0 ? "IEEE 952 fit" : "", tau, fit, kBlack, 1.0, true});
    if (!first) {
      first = &a;
      first_name = name;
    }
    ++i;
  }
  if (first) {
    const std::vector<double> span = {tau_lo, tau_hi};
    const double N = term(*first, "white"), B = term(*first, "bias_instability"), K = term(*first, "random_walk");
    const std::string unit = gyro ? "°/√h" : "(m/s)/√h";
    if (N > 0) {
      const double shown = N * (gyro ? kRadToDeg * 60.0 : 60.0);
      char label[96];
      std::snprintf(label, sizeof label, "slope −½: N = %.3g %s at τ = 1 s (%s)", shown, unit.c_str(),
                    first_name.c_str());
      c.series.push_back({label, span, {N * k / std::sqrt(span[0]), N * k / std::sqrt(span[1])}, kGray, 1.2});
      c.series.push_back({"", {1.0}, {N * k}, kGray, 1.0, false, true});
    }
    if (B > 0) {
      char label[96];
      std::snprintf(label, sizeof label, "slope 0: 0.664·B, B = %.3g %s", B * k, gyro ? "°/h" : "µg");
      c.series.push_back({label, span, {kFlickerFloor * B * k, kFlickerFloor * B * k}, kGray, 1.2, true});
      if (first->contains("ieee_read_offs") && (*first)["ieee_read_offs"].contains("tau_at_minimum_s")) {
        const double tm = (*first)["ieee_read_offs"]["tau_at_minimum_s"].get<double>();
        c.series.push_back({"", {tm}, {model(*first, tm) * k}, kGray, 1.0, false, true});
      }
    }
    if (K > 0) {
      char label[96];
      std::snprintf(label, sizeof label, "slope +½: K read at τ = 3 s");
      c.series.push_back({label, span, {K * k * std::sqrt(span[0] / 3), K * k * std::sqrt(span[1] / 3)}, kGray, 1.2});
      c.series.push_back({"", {3.0}, {K * k}, kGray, 1.0, false, true});
    }
    const std::string axis_name = first_name;
    if (const auto Ns = spec_limit(noise, axis_name, "white"))
      c.series.push_back(
          {"spec sheet N", span, {*Ns * k / std::sqrt(span[0]), *Ns * k / std::sqrt(span[1])}, kRed, 1.4, true});
    if (const auto Bs = spec_limit(noise, axis_name, "bias_instability"))
      c.series.push_back(
          {"spec sheet 0.664·B", span, {kFlickerFloor * *Bs * k, kFlickerFloor * *Bs * k}, kRed, 1.4, true});
  }
  const auto png = dir / (gyro ? "allan_gyro.png" : "allan_accel.png");
  r.render(c, png);
  return {"characterization", png,
          std::string("Allan deviation of the ") + (gyro ? "gyroscopes" : "accelerometers") + " with " +
              level_text(noise) +
              " bounds, the fitted IEEE 952 model, the slope lines and read-off points of the first axis, "
              "and the spec sheet."};
}

void preprocessing_figures(const Csv& p, ChartRenderer& r, const std::filesystem::path& dir, std::vector<Figure>& out) {
  const std::vector<double>& t = p.col("t_s");
  for (const char* ch : {"gx", "gy", "gz", "ax", "ay", "az"}) {
    const std::string s(ch);
    if (!p.has(s + "_raw")) continue;
    const bool gyro = ch[0] == 'g';
    const double k = gyro ? kRadToDeg : 1.0;
    ChartSpec c;
    c.title = s + ": raw, outliers removed and low-passed (paper Figs. 6–9)";
    c.x_label = "time [s]";
    c.y_label = gyro ? s + " [°/s]" : s + " [m/s²]";
    c.series.push_back({"raw", t, scaled(p.col(s + "_raw"), k), {170, 170, 170}, 1.0});
    c.series.push_back({"3σ outliers removed", t, scaled(p.col(s + "_cleaned"), k), palette(0), 1.0});
    c.series.push_back({"sinc low-pass", t, scaled(p.col(s + "_lowpassed"), k), palette(1), 2.0});
    const auto png = dir / ("preprocessing_" + s + ".png");
    r.render(c, png);
    out.push_back(
        {"alignment", png,
         "Channel " + s +
             " of the alignment log: raw, after the 3σ outlier removal, and after the windowed-sinc low-pass."});
  }
}

void alignment_figures(const json& a, const Csv& csv, ChartRenderer& r, const std::filesystem::path& dir,
                       std::vector<Figure>& out) {
  const std::vector<double>& t = csv.col("t_s");
  {
    ChartSpec c;
    c.title = "Coarse alignment: yaw standard deviation over the sliding window (paper Fig. 11)";
    c.x_label = "time [s]";
    c.y_label = "std of yaw over the window [°]";
    c.log_y = true;
    c.series.push_back({"yaw window std", t, csv.col("yaw_window_std_deg"), palette(0), 2.0});
    const double thr = a["coarse"].value("threshold_deg", 0.1), stop = a["coarse"].value("stop_time_s", 0.0);
    const double t_end = *std::max_element(t.begin(), t.end());
    c.series.push_back({"threshold", {0.0, std::min(t_end, 3 * stop + 1)}, {thr, thr}, kRed, 1.5, true});
    double top = thr;
    for (double v : csv.col("yaw_window_std_deg"))
      if (std::isfinite(v)) top = std::max(top, v);
    char label[64];
    std::snprintf(label, sizeof label, "stop at %.1f s", stop);
    c.series.push_back({label, {stop, stop}, {thr / 10, top}, kBlack, 1.5});
    const auto png = dir / "coarse_yaw_window_std.png";
    r.render(c, png);
    out.push_back({"alignment", png,
                   "The automatic stop: the standard deviation of the running coarse yaw over the last window falls "
                   "below the threshold."});
  }
  const bool ref = csv.has("yaw_error_deg");
  const char* angles[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    const std::string ang = angles[i];
    ChartSpec c;
    if (ref) {
      c.title = "Attitude error against the reference: " + ang + " (paper Figs. 14–16)";
      c.y_label = ang + " error [°]";
      std::vector<double> coarse_t, coarse_e, fine_t, fine_e;
      const auto& e = csv.col(ang + "_error_deg");
      const auto& cr = csv.col("coarse_" + ang + "_deg");
      for (std::size_t k = 0; k < t.size(); ++k) {
        if (std::isfinite(cr[k])) {
          coarse_t.push_back(t[k]);
          coarse_e.push_back(e[k]);
        } else {
          fine_t.push_back(t[k]);
          fine_e.push_back(e[k]);
        }
      }
      c.series.push_back({"coarse (running)", coarse_t, coarse_e, palette(0), 1.6});
      c.series.push_back({"fine (EKF)", fine_t, fine_e, palette(1), 2.0});
    } else {
      c.title = "Coarse attitude: " + ang + " (paper Figs. 14–16)";
      c.y_label = ang + " [°]";
      c.series.push_back({"coarse (running)", t, csv.col("coarse_" + ang + "_deg"), palette(0), 1.6});
    }
    c.x_label = "time [s]";
    const auto png = dir / ("coarse_" + ang + ".png");
    r.render(c, png);
    out.push_back({"alignment", png,
                   ref ? "Error of the " + ang + " estimate against the reference, coarse stage then fine stage."
                       : "The running coarse " + ang + "."});
  }
  for (int i = 0; i < 3; ++i) {
    const std::string ang = angles[i];
    ChartSpec c;
    c.title = "Fine alignment: " + ang + " with ±3σ";
    c.x_label = "time [s]";
    c.y_label = ang + " [°]";
    std::vector<double> ft, v, lo, hi;
    const auto& est = csv.col("fine_" + ang + "_deg");
    const auto& sg = csv.col("fine_" + ang + "_sigma_deg");
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!std::isfinite(est[k])) continue;
      ft.push_back(t[k]);
      v.push_back(est[k]);
      lo.push_back(est[k] - 3 * sg[k]);
      hi.push_back(est[k] + 3 * sg[k]);
    }
    if (!lo.empty()) {  // the band, with a quarter of its height free above it for the legend
      const double bottom = *std::min_element(lo.begin(), lo.end()), top = *std::max_element(hi.begin(), hi.end());
      c.y_min = bottom - 0.05 * (top - bottom);
      c.y_max = top + 0.3 * (top - bottom);
    }
    c.series.push_back({"EKF estimate", ft, v, palette(0), 2.0});
    c.series.push_back({"±3σ", ft, lo, palette(1), 1.2, true});
    c.series.push_back({"", ft, hi, palette(1), 1.2, true});
    const auto png = dir / ("fine_" + ang + ".png");
    r.render(c, png);
    out.push_back({"alignment", png, "The 21-state EKF's " + ang + " and its ±3σ band."});
  }
}

Figure accel_residuals(const json& j, ChartRenderer& r, const std::filesystem::path& dir) {
  ChartSpec c;
  c.title = "Accelerometer calibration: |f| − g at each pose";
  c.x_label = "pose";
  c.y_label = "| |f| − g | [µg]";
  c.log_y = true;
  std::vector<double> idx, before, after;
  int i = 1;
  for (const auto& s : j.at("segments_used")) {
    idx.push_back(i++);
    before.push_back(std::abs(s.value("residual_before_mps2", 0.0)) * kMps2ToUg);
    after.push_back(std::abs(s.value("residual_mps2", 0.0)) * kMps2ToUg);
  }
  c.series.push_back({"nominal model", idx, before, kGray, 1.2, false, true});
  c.series.push_back({"calibrated", idx, after, palette(0), 1.2, false, true});
  c.x_min = 0.5;
  c.x_max = static_cast<double>(idx.size()) + 0.5;
  const auto png = dir / "calibration_accel_residuals.png";
  r.render(c, png);
  return {"calibration", png,
          "Residual of |f| against local gravity at every static pose, with the nominal model and after calibration."};
}

Figure gyro_residuals(const json& j, ChartRenderer& r, const std::filesystem::path& dir) {
  ChartSpec c;
  const bool table = j.contains("table");
  c.title = table ? "Gyro calibration: residual per window (static, rate plateaus, turns)"
                  : "Gyro calibration: gravity direction after each motion";
  c.x_label = table ? "window" : "motion";
  c.y_label = table ? "|residual| [°/h]" : "direction misfit [°]";
  c.log_y = true;
  std::vector<double> idx, before, after;
  int i = 1;
  for (const auto& s : j.at("segments_used")) {
    idx.push_back(i++);
    if (table) {
      double b2 = 0, a2 = 0;
      for (int a = 0; a < 3; ++a) {
        b2 += std::pow(s["residual_before_rad_s"][a].get<double>(), 2);
        a2 += std::pow(s["residual_rad_s"][a].get<double>(), 2);
      }
      before.push_back(std::sqrt(b2) * kRadSToDegH);
      after.push_back(std::sqrt(a2) * kRadSToDegH);
    } else {
      before.push_back(s.value("residual_before_rad", 0.0) * kRadToDeg);
      after.push_back(s.value("residual_rad", 0.0) * kRadToDeg);
    }
  }
  c.series.push_back({"nominal model", idx, before, kGray, 1.2, false, true});
  c.series.push_back({"calibrated", idx, after, palette(0), 1.2, false, true});
  c.x_min = 0.5;
  c.x_max = static_cast<double>(idx.size()) + 0.5;
  const auto png = dir / "calibration_gyro_residuals.png";
  r.render(c, png);
  return {"calibration", png,
          table ? "Residual of each table window (rate plateaus, static positions, turns) with the nominal model and "
                  "after calibration."
                : "Misfit of the gravity direction after each motion between poses, nominal and calibrated."};
}

// Per rate plateau, the residual along the table axis as a scale-factor error: the linearity of
// each gyro over the plan's rates (IEEE 952 nonlinearity and asymmetry are read from these).
std::optional<Figure> gyro_plateaus(const json& j, ChartRenderer& r, const std::filesystem::path& dir) {
  if (!j.contains("runs") || !j.contains("table")) return std::nullopt;
  std::map<std::string, Eigen::Vector3d> axis_of;
  for (const auto& run : j["runs"])
    axis_of[run.value("name", "")] =
        Eigen::Vector3d(run["table_axis_b"][0].get<double>(), run["table_axis_b"][1].get<double>(),
                        run["table_axis_b"][2].get<double>());
  ChartSpec c;
  c.title = "Gyro calibration: scale-factor error at each rate plateau";
  c.x_label = "table rate [°/s]";
  c.y_label = "residual along the table axis / rate [ppm]";
  std::map<std::string, Series> by_run;
  int i = 0;
  for (const auto& s : j.at("segments_used")) {
    if (s.value("kind", "") != "rate") continue;
    const std::string run = s.value("run", "");
    const auto it = axis_of.find(run);
    if (it == axis_of.end()) continue;
    const double rate_deg = s.value("rate_deg_s", 0.0);
    const Eigen::Vector3d res(s["residual_rad_s"][0].get<double>(), s["residual_rad_s"][1].get<double>(),
                              s["residual_rad_s"][2].get<double>());
    auto& series = by_run[run];
    if (series.name.empty()) series = {"run " + run, {}, {}, palette(i++), 1.2, false, true};
    series.x.push_back(rate_deg);
    series.y.push_back(res.dot(it->second) / (rate_deg / kRadToDeg) * 1e6);
  }
  if (by_run.empty()) return std::nullopt;
  double lo = 0.0, hi = 0.0;
  for (auto& [name, series] : by_run) {
    for (double x : series.x) lo = std::min(lo, x), hi = std::max(hi, x);
    c.series.push_back(series);
  }
  c.series.push_back({"", {lo, hi}, {0.0, 0.0}, kGray, 1.0});
  c.x_min = lo - 0.08 * (hi - lo);
  c.x_max = hi + 0.08 * (hi - lo);
  const auto png = dir / "calibration_gyro_plateaus.png";
  r.render(c, png);
  return Figure{
      "calibration", png,
      "Residual along the table axis at every rate plateau, as a scale-factor error, per run: the ± plateaus give the "
      "scale-factor nonlinearity and asymmetry."};
}

Figure dt_histogram(const json& inspect, ChartRenderer& r, const std::filesystem::path& dir) {
  ChartSpec c;
  const json& h = inspect.at("dt_histogram");
  const double median =
      inspect.contains("dt_s") && inspect["dt_s"].contains("median") ? inspect["dt_s"]["median"].get<double>() : 0.0;
  char title[128];
  std::snprintf(title, sizeof title, "Sampling interval Δt of the log (median %.6g ms)", median * 1e3);
  c.title = title;
  c.x_label = "Δt − median [µs]";
  c.y_label = "samples";
  std::vector<double> x, y;
  const auto& edges = h.at("edges_s");
  const auto& counts = h.at("counts");
  for (std::size_t i = 0; i + 1 < edges.size() && i < counts.size(); ++i) {
    const double a = (edges[i].get<double>() - median) * 1e6, b = (edges[i + 1].get<double>() - median) * 1e6,
                 n = counts[i].get<double>();
    x.insert(x.end(), {a, a, b, b});
    y.insert(y.end(), {0.0, n, n, 0.0});
  }
  c.series.push_back({"", x, y, palette(0), 1.5});
  const auto png = dir / "dt_histogram.png";
  r.render(c, png);
  return {"log", png, "Histogram of the time between consecutive samples (inspect.json)."};
}

// One figure of the unit's history: the three axes of a figure against the session, ±1σ bars.
std::optional<Figure> history_figure(const json& h, const char* key, const char* what, const char* unit, double k,
                                     ChartRenderer& r, const std::filesystem::path& dir) {
  const json& p = h.at("parameters");
  ChartSpec c;
  c.title = std::string(what) + " of unit " + h.value("serial", std::string()) + " over its sessions (±1σ)";
  c.x_label = "session (oldest first; dates in the table)";
  c.y_label = std::string(what) + " [" + unit + "]";
  c.legend = ChartSpec::Legend::kTopRight;
  std::size_t sessions = 0;
  double lo = INFINITY, hi = -INFINITY;
  for (int a = 0; a < 3; ++a) {
    const std::string name = std::string(key) + "_" + "xyz"[a];
    if (!p.contains(name)) continue;
    const auto values = p.at(name).at("values").get<std::vector<double>>();
    const auto sigmas = p.at(name).at("sigmas").get<std::vector<double>>();
    sessions = std::max(sessions, values.size());
    Series pts{
        std::string("xyz").substr(static_cast<std::size_t>(a), 1) + " axis", {}, {}, palette(a), 2.0, false, true};
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double x = static_cast<double>(i + 1) + 0.08 * (a - 1);  // the three axes side by side
      pts.x.push_back(x);
      pts.y.push_back(values[i] * k);
      c.series.push_back({"", {x, x}, {(values[i] - sigmas[i]) * k, (values[i] + sigmas[i]) * k}, palette(a), 1.2});
      lo = std::min(lo, (values[i] - sigmas[i]) * k);
      hi = std::max(hi, (values[i] + sigmas[i]) * k);
    }
    c.series.push_back(pts);
  }
  if (sessions < 2) return std::nullopt;
  const double span = hi > lo ? hi - lo : std::max(1e-9, std::abs(hi));
  c.y_min = lo - 0.1 * span;  // room above the points for the legend
  c.y_max = hi + 0.45 * span;
  c.x_min = 0.5;
  c.x_max = static_cast<double>(sessions) + 0.5;
  std::string file_key = key;
  for (char& ch : file_key)
    if (ch == '.') ch = '_';
  const auto file = dir / ("history_" + file_key + ".png");
  r.render(c, file);
  return Figure{"history", file,
                std::string(what) +
                    " of each session's calibration with its 1σ (history.json); the scatter beyond the bars is the "
                    "unit's turn-on repeatability, tabulated above."};
}

void history_figures(const json& h, ChartRenderer& r, const std::filesystem::path& dir, std::vector<Figure>& out) {
  if (!h.contains("sessions") || h.at("sessions").size() < 2) return;
  const struct {
    const char* key;
    const char* what;
    const char* unit;
    double k;
  } kShown[] = {{"gyro.bias", "Gyro bias", "°/h", kRadSToDegH},
                {"accel.bias", "Accelerometer bias", "µg", kMps2ToUg},
                {"gyro.scale_factor", "Gyro scale factor", "ppm", 1e6},
                {"accel.scale_factor", "Accelerometer scale factor", "ppm", 1e6}};
  for (const auto& s : kShown)
    if (auto f = history_figure(h, s.key, s.what, s.unit, s.k, r, dir)) out.push_back(*f);
}

}  // namespace

std::vector<Figure> render_figures(const Results& res, ChartRenderer& r, const std::filesystem::path& dir) {
  std::vector<Figure> out;
  if (res.noise) {
    for (bool gyro : {true, false}) {
      bool any = false;
      for (const char* a : {"x", "y", "z"})
        any = any || res.noise->at("axes").contains(std::string(gyro ? "gyro_" : "accel_") + a);
      if (any) out.push_back(allan_figure(*res.noise, gyro, r, dir));
    }
  }
  if (res.accel) out.push_back(accel_residuals(*res.accel, r, dir));
  if (res.gyro) {
    out.push_back(gyro_residuals(*res.gyro, r, dir));
    if (auto f = gyro_plateaus(*res.gyro, r, dir)) out.push_back(*f);
  }
  if (res.preprocessing) preprocessing_figures(*res.preprocessing, r, dir, out);
  if (res.alignment && res.alignment_csv) alignment_figures(*res.alignment, *res.alignment_csv, r, dir, out);
  if (res.inspect && res.inspect->contains("dt_histogram")) out.push_back(dt_histogram(*res.inspect, r, dir));
  if (res.history) history_figures(*res.history, r, dir, out);
  if (res.thermal) thermal_figures(*res.thermal, r, dir, out);
  for (Figure& fig : out)
    if (const auto* d = r.drawn(fig.png)) std::tie(fig.charts, fig.columns) = *d;
  return out;
}

}  // namespace inswb::report::detail
