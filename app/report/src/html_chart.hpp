#pragma once
// Private: a ChartSpec as an interactive dygraphs chart of report.html (docs/report.md "The HTML
// page"), and the page's own script that the charts call.
#include <cstddef>
#include <string>
#include <vector>

#include "chart.hpp"

namespace inswb::report::detail {

/// The most points the page draws of one series: the demo's preprocessing channels have 360 000.
inline constexpr std::size_t kPageMaxPoints = 4000;

/// The indices a page keeps of `n` points of the series `ys` (NaN: a point not drawn), shared by
/// all of them so that a hover reads every series at one x: the first and last drawn point and,
/// in each of max_points / (2 · ys.size()) stretches of consecutive indices, each series' minimum
/// and maximum (its envelope). Ascending; all of 0..n-1 when n <= max_points.
std::vector<std::size_t> envelope_indices(std::size_t n, const std::vector<std::vector<double>>& ys,
                                          std::size_t max_points = kPageMaxPoints);

struct ChartHtml {
  std::string html;        // the chart's div, its legend/readout and the script that draws it
  bool decimated = false;  // some series drew fewer points than it has
};

/// `id` names the chart's elements (unique in the page); `first_panel`, for the later panels of a
/// grid, lends its series names to the hover readout (only a grid's first panel has a legend).
ChartHtml chart_html(const ChartSpec& spec, const std::string& id, const ChartSpec* first_panel = nullptr);

/// The script the charts call (inswbChart), with the readout, the band plotter and the page's
/// error counter (data-errors on <html>).
const char* chart_script();

/// Text as HTML: & < > " ' as entities (the page's and the charts' text).
std::string html_escape(const std::string& text);

/// A number for a script, locale-independent and the same bytes for the same double (9 digits).
void append_number(std::string& out, double v);

}  // namespace inswb::report::detail
