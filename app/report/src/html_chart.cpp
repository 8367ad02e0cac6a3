// A ChartSpec as a dygraphs chart (docs/report.md "The HTML page"). dygraphs draws one table of
// rows sorted by x, a column per series: every series' points become rows (the union of the x),
// null where a column has no point. A line is drawn through its column's points in row order, so
// a series whose x runs backwards (error-bar caps, several segments) is cut into pieces that run
// forwards, the pieces spread over as many columns ("lanes") as overlap, with a NaN row between
// two pieces of one lane (a NaN is a gap even with connectSeparatedPoints).
#include "html_chart.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace inswb::report::detail {
namespace {

using nlohmann::json;

constexpr double kNull = INFINITY;  // a cell without a value; drawn values are finite, NaN is a gap

struct Point {
  double x, y, up;
};

bool drawable(const ChartSpec& c, double x, double y, double up) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(up)) return false;
  return !((c.log_x && x <= 0.0) || (c.log_y && (y <= 0.0 || up <= 0.0)));  // as the PNG (chart.cpp)
}

double upper(const Series& s, std::size_t i) { return i < s.y_upper.size() ? s.y_upper[i] : s.y[i]; }

// Each series' points as the page draws them: the drawable ones, decimated per group of series
// sharing one x vector, so that all of a group keep the same x.
std::vector<std::vector<Point>> points_of(const ChartSpec& c, bool* decimated) {
  const std::size_t n_series = c.series.size();
  std::vector<std::vector<std::size_t>> keep(n_series);
  std::vector<bool> grouped(n_series, false);
  for (std::size_t i = 0; i < n_series; ++i) {
    const Series& s = c.series[i];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (grouped[i] || n <= kPageMaxPoints) continue;
    std::vector<std::size_t> members;
    for (std::size_t j = i; j < n_series; ++j)
      if (!grouped[j] && c.series[j].x == s.x && c.series[j].y.size() >= n) members.push_back(j), grouped[j] = true;
    std::vector<std::vector<double>> ys;
    for (std::size_t j : members) {
      const Series& m = c.series[j];
      std::vector<double> y(n, NAN), up(n, NAN);
      for (std::size_t k = 0; k < n; ++k)
        if (drawable(c, m.x[k], m.y[k], upper(m, k))) y[k] = m.y[k], up[k] = upper(m, k);
      ys.push_back(std::move(y));
      if (!m.y_upper.empty()) ys.push_back(std::move(up));
    }
    const std::vector<std::size_t> idx = envelope_indices(n, ys);
    for (std::size_t j : members) keep[j] = idx;
    *decimated = true;
  }
  std::vector<std::vector<Point>> out(n_series);
  for (std::size_t i = 0; i < n_series; ++i) {
    const Series& s = c.series[i];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const auto add = [&](std::size_t k) {
      if (drawable(c, s.x[k], s.y[k], upper(s, k))) out[i].push_back({s.x[k], s.y[k], upper(s, k)});
    };
    if (!keep[i].empty())
      for (std::size_t k : keep[i]) add(k);
    else
      for (std::size_t k = 0; k < n; ++k) add(k);
  }
  return out;
}

using Piece = std::vector<Point>;

std::vector<Piece> pieces_of(const Series& s, const std::vector<Point>& pts) {
  std::vector<Piece> out;
  if (s.points) {  // markers: nothing joins them, only the rows' order matters
    Piece p(pts);
    std::stable_sort(p.begin(), p.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    if (!p.empty()) out.push_back(std::move(p));
    return out;
  }
  if (s.segments) {  // as VTK pairs the drawn points (chart.cpp): one segment per pair
    for (std::size_t i = 0; i + 1 < pts.size(); i += 2)
      out.push_back(pts[i].x <= pts[i + 1].x ? Piece{pts[i], pts[i + 1]} : Piece{pts[i + 1], pts[i]});
    return out;
  }
  for (const Point& p : pts) {
    if (out.empty() || p.x < out.back().back().x) out.emplace_back();
    out.back().push_back(p);
  }
  return out;
}

// The pieces in as few lanes as do not overlap in x, a NaN point between two pieces of a lane.
std::vector<Piece> lanes_of(const std::vector<Piece>& pieces, bool log_x) {
  std::vector<Piece> lanes;
  for (const Piece& p : pieces) {
    auto lane = std::find_if(lanes.begin(), lanes.end(), [&](const Piece& l) { return l.back().x < p.front().x; });
    if (lane == lanes.end()) {
      lanes.push_back(p);
      continue;
    }
    const double a = lane->back().x, b = p.front().x;
    const double gap = log_x ? std::sqrt(a) * std::sqrt(b) : a + 0.5 * (b - a);
    lane->push_back({gap, NAN, NAN});
    lane->insert(lane->end(), p.begin(), p.end());
  }
  return lanes;
}

struct Column {
  std::size_t series;
  bool band_upper;
  Piece pts;
};

// The table dygraphs draws: row-major cells (kNull where empty) and the rows' x.
struct Table {
  std::vector<double> x, cells;
  std::size_t columns = 0;
};

Table table_of(const std::vector<Column>& cols) {
  std::map<double, std::size_t> rows_at;  // x -> rows it needs: the most points one column has there
  for (const Column& c : cols)
    for (std::size_t i = 0; i < c.pts.size();) {
      std::size_t j = i;
      while (j < c.pts.size() && c.pts[j].x == c.pts[i].x) ++j;
      std::size_t& need = rows_at[c.pts[i].x];
      need = std::max(need, j - i);
      i = j;
    }
  Table t;
  t.columns = cols.size();
  std::map<double, std::size_t> first_row;
  for (const auto& [x, n] : rows_at) {
    first_row[x] = t.x.size();
    t.x.insert(t.x.end(), n, x);
  }
  t.cells.assign(t.x.size() * cols.size(), kNull);
  for (std::size_t c = 0; c < cols.size(); ++c)
    for (std::size_t i = 0; i < cols[c].pts.size();) {
      const std::size_t row = first_row[cols[c].pts[i].x];
      std::size_t k = 0;
      for (; i + k < cols[c].pts.size() && cols[c].pts[i + k].x == cols[c].pts[i].x; ++k) {
        const Point& p = cols[c].pts[i + k];
        t.cells[(row + k) * cols.size() + c] = cols[c].band_upper ? p.up : p.y;
      }
      i += k;
    }
  return t;
}

void append_cell(std::string& out, double v) {
  if (v == kNull)
    out += "null";
  else if (std::isnan(v))
    out += "NaN";
  else
    append_number(out, v);
}

std::string rows_js(const Table& t) {
  std::string out = "[";
  out.reserve(t.x.size() * (t.columns + 1) * 12);
  for (std::size_t r = 0; r < t.x.size(); ++r) {
    out += r ? ",[" : "[";
    append_number(out, t.x[r]);
    for (std::size_t c = 0; c < t.columns; ++c) {
      out += ',';
      append_cell(out, t.cells[r * t.columns + c]);
    }
    out += ']';
  }
  return out + "]";
}

std::string rgb(const std::array<unsigned char, 3>& c) {
  return "rgb(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + ")";
}

// JSON inside a <script>: '<' only occurs in strings, where \u003c keeps "</script>" out.
std::string script_json(const json& j) {
  const std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size());
  for (char ch : s) out += ch == '<' ? std::string("\\u003c") : std::string(1, ch);
  return out;
}

enum class Kind { kLine, kPoints, kSegments, kBand };

Kind kind_of(const Series& s) {
  return !s.y_upper.empty() ? Kind::kBand : s.segments ? Kind::kSegments : s.points ? Kind::kPoints : Kind::kLine;
}

bool same_look(const Series& a, const Series& b) {
  return a.color == b.color && a.width == b.width && a.dashed == b.dashed && kind_of(a) == kind_of(b);
}

// Series i+1 and i+2 are the bounds of series i when they are two dashed lines of one look right
// after a solid one and no third follows (the Allan deviation's 68 % bounds, the fine alignment's
// ±3σ): the readout gives them in brackets after its value.
std::vector<long> owners_of(const ChartSpec& c) {
  const std::size_t n = c.series.size();
  std::vector<long> owner(n, -1);
  for (std::size_t i = 0; i + 2 < n; ++i) {
    const Series &m = c.series[i], &a = c.series[i + 1], &b = c.series[i + 2];
    if (kind_of(m) != Kind::kLine || m.dashed || kind_of(a) != Kind::kLine || !a.dashed || !same_look(a, b)) continue;
    if (i + 3 < n && same_look(a, c.series[i + 3])) continue;
    owner[i + 1] = owner[i + 2] = static_cast<long>(i);
  }
  return owner;
}

// The readout's name of each series: its own; a grid panel's unnamed series the first panel's
// (same series, same looks); else the nearest named series of the same colour and kind (a curve
// drawn in pieces, a range's second line); in a chart without names the y axis's; "" when none:
// not in the readout.
std::vector<std::string> readout_names(const ChartSpec& c, const ChartSpec* first) {
  const std::size_t n = c.series.size();
  bool borrow = first && first != &c && first->series.size() == n;
  for (std::size_t i = 0; borrow && i < n; ++i) {
    const Series &a = c.series[i], &b = first->series[i];
    borrow = a.color == b.color && a.dashed == b.dashed && kind_of(a) == kind_of(b);
  }
  const bool named = std::any_of(c.series.begin(), c.series.end(), [](const Series& s) { return !s.name.empty(); });
  std::vector<std::string> names(n);
  for (std::size_t i = 0; i < n; ++i) {
    names[i] = c.series[i].name;
    if (names[i].empty() && borrow) names[i] = first->series[i].name;
    for (std::size_t d = 1; names[i].empty() && d < n; ++d)
      for (const std::size_t j : {i - d, i + d}) {  // i - d wraps past 0 to beyond n: skipped
        if (j >= n || !names[i].empty()) continue;
        const Series& s = c.series[j];
        if (!s.name.empty() && s.color == c.series[i].color && kind_of(s) == kind_of(c.series[i])) names[i] = s.name;
      }
    if (names[i].empty() && !named && !borrow) names[i] = c.y_label.empty() ? "y" : c.y_label;
  }
  return names;
}

json legend_entries(const ChartSpec& c) {
  json out = json::array();
  std::vector<std::string> seen;
  for (const Series& s : c.series) {
    if (s.name.empty() || std::find(seen.begin(), seen.end(), s.name) != seen.end()) continue;
    seen.push_back(s.name);
    const Kind k = kind_of(s);
    out.push_back({{"n", html_escape(s.name)},
                   {"c", rgb(s.color)},
                   {"k", k == Kind::kBand     ? "band"
                         : k == Kind::kPoints ? "points"
                         : s.dashed           ? "dash"
                                              : "line"}});
  }
  return out;
}

// What tells apart curves of one name that overlap (the Allan chart's fit of each axis): the
// solid named curve drawn last before it ("gyro_y"), else the count.
std::string qualifier(const ChartSpec& c, std::size_t i, const std::string& name, std::size_t same) {
  for (std::size_t j = i; j-- > 0;) {
    const Series& s = c.series[j];
    if (kind_of(s) == Kind::kLine && !s.dashed && !s.name.empty() && s.name != name) return s.name;
  }
  return std::to_string(same + 1);
}

// Per readout line its name, colour and columns: the value is the first of `v` with a number in
// the row, the brackets the first of `lo` and of `hi` (a band has only these). Series of one name
// share a line when they do not overlap in x (the pieces of one curve), else are numbered.
json readout_entries(const ChartSpec& c, const ChartSpec* first, const std::vector<std::pair<double, double>>& spans,
                     const std::vector<std::vector<std::size_t>>& cols_of,
                     const std::vector<std::vector<std::size_t>>& upper_cols_of) {
  struct Entry {
    json j;
    std::vector<std::pair<double, double>> spans;
  };
  const std::vector<long> owner = owners_of(c);
  const std::vector<std::string> names = readout_names(c, first);
  std::vector<Entry> entries;
  std::vector<std::size_t> entry_of(c.series.size(), 0);
  const auto add = [](json& list, const std::vector<std::size_t>& cols) {
    for (std::size_t col : cols) list.push_back(col);
  };
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    if (kind_of(c.series[i]) == Kind::kSegments || owner[i] >= 0 || names[i].empty()) continue;
    const double lo = spans[i].first, hi = spans[i].second;
    std::size_t e = 0, same = 0;
    for (; e < entries.size(); ++e) {
      if (entries[e].j["name"] != names[i]) continue;
      ++same;
      if (std::none_of(entries[e].spans.begin(), entries[e].spans.end(),
                       [&](const auto& s) { return s.first < hi && lo < s.second; }))
        break;
    }
    if (e == entries.size()) {
      const std::string shown = same ? names[i] + " (" + qualifier(c, i, names[i], same) + ")" : names[i];
      entries.push_back({{{"name", names[i]},
                          {"n", html_escape(shown)},
                          {"c", rgb(c.series[i].color)},
                          {"v", json::array()},
                          {"lo", json::array()},
                          {"hi", json::array()}},
                         {}});
    }
    entries[e].spans.push_back(spans[i]);
    entry_of[i] = e;
    json& j = entries[e].j;
    add(kind_of(c.series[i]) == Kind::kBand ? j["lo"] : j["v"], cols_of[i]);
    add(j["hi"], upper_cols_of[i]);
  }
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const long o = owner[i];
    if (o < 0 || names[static_cast<std::size_t>(o)].empty()) continue;
    const bool lower = i == static_cast<std::size_t>(o) + 1;
    add(entries[entry_of[static_cast<std::size_t>(o)]].j[lower ? "lo" : "hi"], cols_of[i]);
  }
  json out = json::array();
  for (Entry& e : entries) {
    e.j.erase("name");
    out.push_back(e.j);
  }
  return out;
}

}  // namespace

ChartHtml chart_html(const ChartSpec& spec, const std::string& id, const ChartSpec* first_panel) {
  ChartHtml out;
  const std::vector<std::vector<Point>> pts = points_of(spec, &out.decimated);
  std::vector<Column> cols;
  std::vector<std::vector<std::size_t>> cols_of(spec.series.size()), upper_cols_of(spec.series.size());
  for (std::size_t i = 0; i < spec.series.size(); ++i)
    for (const Piece& lane : lanes_of(pieces_of(spec.series[i], pts[i]), spec.log_x)) {
      cols_of[i].push_back(cols.size() + 1);  // dygraphs' column: 0 is x
      cols.push_back({i, false, lane});
      if (spec.series[i].y_upper.empty()) continue;
      upper_cols_of[i].push_back(cols.size() + 1);
      cols.push_back({i, true, lane});
    }
  const Table table = table_of(cols);
  std::vector<std::pair<double, double>> spans;
  for (const auto& p : pts) {
    std::pair<double, double> span{INFINITY, -INFINITY};
    for (const Point& q : p) span = {std::min(span.first, q.x), std::max(span.second, q.x)};
    spans.push_back(span);
  }
  if (table.x.empty()) {
    out.html = "<div class=\"chart-box\"><p class=\"nodata\" id=\"" + id + "\">" + html_escape(spec.title) +
               ": no point to draw.</p></div>\n";
    return out;
  }
  json labels = json::array({"x"}), colors = json::array(), per_series = json::object();
  json bands = json::array(), diamonds = json::array();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const Series& s = spec.series[cols[c].series];
    const std::string label = "s" + std::to_string(c + 1);
    labels.push_back(label);
    colors.push_back(rgb(s.color));
    json o = {{"strokeWidth", std::max(1.0, s.width)}, {"connectSeparatedPoints", !s.points}};
    if (s.dashed) o["strokePattern"] = {6, 4};
    if (s.points) {
      o["strokeWidth"] = 0;
      o["drawPoints"] = true;
      o["pointSize"] = std::max(1.5, 0.45 * s.marker_size);
      if (s.marker == Series::Marker::kDiamond) diamonds.push_back(label);
    }
    if (!s.y_upper.empty() || s.segments) o["highlightCircleSize"] = 0;
    if (cols[c].band_upper) bands.push_back({"s" + std::to_string(c), label});
    per_series[label] = o;
  }
  json opts = {{"labels", labels},
               {"colors", colors},
               {"series", per_series},
               {"title", html_escape(spec.title)},
               {"xlabel", html_escape(spec.x_label)},
               {"ylabel", html_escape(spec.y_label)},
               {"axes",
                {{"x", {{"logscale", spec.log_x}, {"pixelsPerLabel", first_panel ? 36 : 60}}},
                 {"y", {{"logscale", spec.log_y}}}}}};
  if (spec.x_max > spec.x_min) opts["dateWindow"] = {spec.x_min, spec.x_max};
  if (spec.y_max > spec.y_min) opts["valueRange"] = {spec.y_min, spec.y_max};
  json meta = {{"x", html_escape(spec.x_label.empty() ? std::string("x") : spec.x_label)},
               {"legend", legend_entries(spec)},
               {"readout", readout_entries(spec, first_panel, spans, cols_of, upper_cols_of)},
               {"bands", bands},
               {"diamonds", diamonds}};
  out.html = "<div class=\"chart-box\"><div class=\"chart\" id=\"" + id + "\" role=\"img\" aria-label=\"" +
             html_escape(spec.title) + "\"></div><div class=\"readout\" id=\"" + id + "-readout\"></div></div>\n" +
             "<script>inswbChart(\"" + id + "\"," + script_json(meta) + "," + rows_js(table) + "," + script_json(opts) +
             ");</script>\n";
  return out;
}

void append_number(std::string& out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, r.ptr);
}

}  // namespace inswb::report::detail
