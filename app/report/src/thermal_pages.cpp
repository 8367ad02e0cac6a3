// The thermal calibration's pages (docs/report.md "Thermal calibration"): the tables and the
// pages, with the figures of thermal_figures.cpp, from the structures thermal_read.cpp reads.
#include "thermal_pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/devices/units.hpp>
#include <string>

#include "thermal_data.hpp"

namespace inswb::report::detail {

using nlohmann::json;

// ---- units and names at the edge -------------------------------------------------------------

Edge edge(const std::string& si_unit) {
  if (si_unit == "m/s^2") return {units::mps2_to_ug(1.0), "µg"};
  if (si_unit == "rad/s") return {units::rad_s_to_deg_h(1.0), "°/h"};
  if (si_unit == "1") return {1e6, "ppm"};
  if (si_unit == "rad") return {units::rad_to_arcsec(1.0), "arcsec"};
  return {1.0, si_unit};  // counts
}

std::string shown(std::string name) {
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}
std::string triad_title(const std::string& sensor) {
  return sensor == "gyro" ? "gyroscopes" : sensor == "accelerometer" ? "accelerometers" : sensor;
}

std::string fmt(const char* f, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
// A value with its 1σ at a precision the σ sets (two significant digits of σ).
std::string pm(double v, double s, const std::string& unit) {
  if (!std::isfinite(v)) return "—";
  const std::string u = unit.empty() ? "" : " " + unit;
  if (!(s > 0.0) || !std::isfinite(s)) return fmt("%.4g", v) + u;
  const int digits = std::clamp(1 - static_cast<int>(std::floor(std::log10(s))), 0, 6);
  char f[32];
  std::snprintf(f, sizeof f, "%%.%df ± %%.%df", digits, digits);
  return fmt(f, v, s) + u;
}
std::string tail(const std::string& path, std::size_t n) {
  if (path.size() <= n) return path;
  std::size_t cut = path.size() - n;
  while (cut < path.size() && (static_cast<unsigned char>(path[cut]) & 0xC0) == 0x80) ++cut;
  return "…" + path.substr(cut);
}

std::vector<const HeldOut*> held_of(const Thermal& th, const Triad& t) {
  std::vector<const HeldOut*> out;
  for (const HeldOut& h : th.held_out)
    if (h.of(t)) out.push_back(&h);
  return out;
}

const HeldOut::Value* value_of(const HeldOut& h, const std::string& name) {
  for (const auto& v : h.values)
    if (v.name == name) return &v;
  return nullptr;
}

namespace {

using Rows = std::vector<std::vector<std::string>>;

void figures_of(Document& pdf, const std::vector<Figure>& figs, const std::string& section,
                const std::string& png_part = "") {
  for (const auto& f : figs)
    if (f.section == section && f.png.filename().string().find(png_part) != std::string::npos) pdf.figure(f);
}

void notes(Document& pdf, const std::vector<std::string>& ns) {
  for (const auto& n : ns) pdf.paragraph("Note: " + n, 8);
}

void plateau_table(Document& pdf, const Triad& t) {
  Rows rows;
  for (const Plateau& p : t.plateaus)
    rows.push_back({tail(p.file, 42), fmt("%.2f", p.mean), fmt("%.2f to %.2f", p.min, p.max),
                    fmt("%.3f", p.rate * 60.0), p.settled ? "yes" : "NO"});
  pdf.table({"plateau calibration", "T mean [°C]", "T range [°C]", "|dT/dt| [°C/min]", "settled"}, rows,
            {222, 62, 90, 82, 47});
}

void parameter_table(Document& pdf, const Triad& t) {
  Rows rows;
  for (const Parameter& p : t.parameters) {
    const Edge e = edge(p.unit);
    if (!p.determined) {
      rows.push_back({shown(p.name), "—", "not determined", "", "", "", ""});
      continue;
    }
    const std::string slope =
        p.fit.c.size() > 1 ? pm(p.fit.c[1] * e.k, std::sqrt(std::max(0.0, p.fit.cov(1, 1))) * e.k, e.unit + "/°C")
                           : std::string("— (constant)");
    double worst = NAN;
    for (const auto& pt : p.points)
      if (std::isfinite(pt.left_out))
        worst = std::isfinite(worst) ? std::max(worst, std::abs(pt.left_out)) : std::abs(pt.left_out);
    rows.push_back({shown(p.name), std::to_string(p.order),
                    pm(p.fit.c[0] * e.k, std::sqrt(std::max(0.0, p.fit.cov(0, 0))) * e.k, e.unit), slope,
                    std::isfinite(worst) ? fmt("%.3g ", worst * e.k) + e.unit : "—",
                    std::isfinite(p.reduced_chi2) && !p.points.empty() ? fmt("%.2f", p.reduced_chi2) : "—",
                    std::isfinite(p.sigma_inflation) && !p.points.empty() ? fmt("%.2f", p.sigma_inflation) : "—"});
  }
  pdf.table({"parameter", "order", "at T_ref ± 1σ", "slope at T_ref ± 1σ", "max |left-out|", "χ²/ν", "σ ×"}, rows,
            {88, 32, 112, 122, 75, 37, 37});
}

// Value − fit at each plateau in the parameter's unit, the held-out plateaus (†) against the
// prediction; at most 8 temperatures to a table.
void residual_table(Document& pdf, const Triad& t, const std::vector<const HeldOut*>& held) {
  struct Column {
    std::string head;
    std::size_t plateau;
    const HeldOut* held;
  };
  std::vector<Column> cols;
  const std::size_t n = t.parameters.empty() ? 0 : t.parameters.front().points.size();
  for (std::size_t i = 0; i < n; ++i) cols.push_back({fmt("%.1f", t.parameters.front().points[i].T), i, nullptr});
  for (const HeldOut* h : held) cols.push_back({fmt("%.1f †", h->T), 0, h});
  for (std::size_t start = 0; start < cols.size(); start += 8) {
    const std::size_t end = std::min(cols.size(), start + 8);
    std::vector<std::string> header = {"value − fit at T [°C]", "unit"};
    std::vector<double> widths = {100, 43};
    const double w = std::min(60.0, 360.0 / static_cast<double>(end - start));
    for (std::size_t k = start; k < end; ++k) header.push_back(cols[k].head), widths.push_back(w);
    Rows rows;
    for (const Parameter& p : t.parameters) {
      const Edge e = edge(p.unit);
      std::vector<double> v;
      double largest = 0.0;
      for (std::size_t k = start; k < end; ++k) {
        double x = NAN;
        if (!cols[k].held && cols[k].plateau < p.points.size()) x = p.points[cols[k].plateau].residual;
        if (cols[k].held)
          if (const HeldOut::Value* hv = value_of(*cols[k].held, p.name)) x = hv->value - hv->predicted;
        v.push_back(x * e.k);
        if (std::isfinite(v.back())) largest = std::max(largest, std::abs(v.back()));
      }
      // One number of decimals a row, three significant digits of its largest: the columns align.
      const int decimals = largest > 0.0 ? std::clamp(2 - static_cast<int>(std::floor(std::log10(largest))), 0, 6) : 0;
      std::vector<std::string> row = {shown(p.name), e.unit};
      for (double x : v)
        row.push_back(std::isfinite(x) ? fmt(("%." + std::to_string(decimals) + "f").c_str(), x) : "—");
      rows.push_back(row);
    }
    pdf.table(header, rows, widths);
  }
  if (!held.empty()) pdf.paragraph("† held out: the plateau's value minus the fit's prediction at its temperature.", 8);
}

void held_out_table(Document& pdf, const std::vector<const HeldOut*>& held) {
  Rows rows;
  for (const HeldOut* h : held) {
    const HeldOut::Value* w = nullptr;
    for (const auto& v : h->values)
      if (std::isfinite(v.z) && (!w || std::abs(v.z) > std::abs(w->z))) w = &v;
    rows.push_back({tail(h->file, 42), fmt("%.2f", h->T), std::isfinite(h->worst) ? fmt("%.2f σ", h->worst) : "—",
                    w ? shown(w->name) + fmt(" (%+.2f σ)", w->z) : "—"});
  }
  pdf.table({"held-out plateau", "T [°C]", "worst |z|", "worst parameter"}, rows, {222, 55, 65, 161});
  pdf.paragraph(
      "z = (value − prediction) / √(σ² + σ_pred²) for every parameter: a fit that predicts the plateau it did not see "
      "keeps |z| within about 3.",
      8);
}

void triad_pages(Document& pdf, const Thermal& th, const Triad& t, const std::vector<Figure>& figs) {
  pdf.new_page();
  pdf.heading("Thermal calibration: " + triad_title(t.sensor));
  bool points = false;
  for (const Parameter& p : t.parameters) points = points || !p.points.empty();
  const std::string units = std::string("bias in ") +
                            (t.input_unit == "counts" ? "counts"
                             : t.sensor == "gyro"     ? "°/h"
                                                      : "µg") +
                            ", scale factor in ppm, misalignment in arcsec. ";
  const std::string range = fmt("T_ref %.1f °C; valid range %.1f", t.t_ref, t.t_min) +
                            fmt(" to %.1f °C, and %.3g °C beyond it (the margin apply accepts). ", t.t_max, t.margin);
  if (points)
    pdf.paragraph(std::to_string(t.plateaus.size()) + " plateaus; " + range +
                  "Every parameter is a polynomial p(T) = Σ c_k (T − T_ref)^k fitted by weighted least squares, its "
                  "order chosen by leave-one-plateau-out cross-validation; " +
                  units + "'max |left-out|': the largest difference between a plateau and the fit made without it.");
  else
    pdf.paragraph(
        "The ramp's changes (next pages) anchored to the calibration below at its temperature: p(T) = Σ c_k "
        "(T − T_ref)^k, c_0 and its σ from that calibration, the higher terms from the ramp; " +
        range + "B" + units.substr(1));
  plateau_table(pdf, t);
  parameter_table(pdf, t);
  notes(pdf, t.notes);
  figures_of(pdf, figs, "thermal:" + t.sensor, "_bias");
  figures_of(pdf, figs, "thermal:" + t.sensor, "_scale_factor");
  figures_of(pdf, figs, "thermal:" + t.sensor, "_misalignment");
  const std::vector<const HeldOut*> held = held_of(th, t);
  if (points) {
    pdf.new_page();  // the heading with its figure, never alone at the foot of a page
    pdf.heading("Residual after compensation at each plateau: " + triad_title(t.sensor));
    figures_of(pdf, figs, "thermal:" + t.sensor, "_residuals");
    residual_table(pdf, t, held);
  }
  if (!held.empty()) {
    pdf.heading("Held-out plateaus: " + triad_title(t.sensor));
    held_out_table(pdf, held);
  }
}

void ramp_pages(Document& pdf, const Ramp& rp, const std::vector<Figure>& figs) {
  pdf.new_page();
  pdf.heading("Thermal ramp: " + triad_title(rp.sensor));
  const Edge e = edge(rp.unit);
  pdf.paragraph(std::to_string(rp.positions) + (rp.positions == 1 ? " position" : " positions") +
                fmt(" at rest while the temperature swept %.1f to %.1f °C", rp.t_min, rp.t_max) +
                fmt("; T_ref %.1f °C. ", rp.t_ref) +
                "Each axis's output against T directly (Niu et al., Sensors 2013): one intercept per position, the "
                "bias change Δb(T) = Σ a_k (T − T_ref)^k, the scale factor's change where the positions load the "
                "axis both ways, the hysteresis h between warming and cooling (up − down) and a gradient term in "
                "dT/dt.");
  Rows rows;
  const Edge sf = edge("1");
  for (const RampAxis& a : rp.axes) {
    if (!a.determined) {
      rows.push_back({shown(a.name), "—", "not determined", "", "", "", ""});
      continue;
    }
    const auto first = [](const Polynomial& p, double k) {
      return p.c.size() ? pm(p.c[0] * k, std::sqrt(std::max(0.0, p.cov(0, 0))) * k) : std::string("—");
    };
    rows.push_back({shown(a.name), std::to_string(a.order), first(a.bias, e.k), first(a.scale, sf.k),
                    a.h ? pm(*a.h * e.k, a.h_sigma.value_or(NAN) * e.k) : "—",
                    a.gradient ? pm(*a.gradient * e.k / 60.0, a.gradient_sigma.value_or(NAN) * e.k / 60.0) : "—",
                    std::isfinite(a.rms) ? fmt("%.3g", a.rms * e.k) : "—"});
  }
  pdf.table({"axis", "order", "slope [" + e.unit + "/°C]", "SF slope [ppm/°C]", "h [" + e.unit + "]",
             "γ [" + e.unit + " per °C/min]", "rms [" + e.unit + "]"},
            rows, {44, 32, 104, 92, 78, 100, 53});
  pdf.paragraph(
      "Slopes at T_ref (a₁ of the bias, s₁ of the scale factor) with 1σ; h: the hysteresis, up − down at one "
      "temperature; γ: the gradient term, the output per °C/min of dT/dt (the unit's internal gradient while "
      "it heats or cools); rms: of the fit's residuals.",
      8);
  notes(pdf, rp.notes);
  for (const RampAxis& a : rp.axes) {
    if (!a.determined && !a.why_not.empty()) pdf.paragraph("Note: " + shown(a.name) + ": " + a.why_not, 8);
    for (const auto& n : a.notes) pdf.paragraph("Note: " + shown(a.name) + ": " + n, 8);
  }
  figures_of(pdf, figs, "thermal_ramp:" + rp.sensor);
}

}  // namespace

void thermal_section(Document& pdf, const json& thermal, const std::vector<Figure>& figs) {
  const Thermal th = read_thermal(thermal, {});
  for (const Triad& t : th.triads) triad_pages(pdf, th, t, figs);
  for (const Ramp& rp : th.ramps) ramp_pages(pdf, rp, figs);
}

}  // namespace inswb::report::detail
