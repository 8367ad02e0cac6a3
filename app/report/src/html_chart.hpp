#pragma once
// Private: a ChartSpec as an interactive dygraphs chart of report.html (docs/report.md "The HTML
// page"), and the page's own script that the charts call.
#include <cstddef>
#include <string>
#include <vector>

#include "chart.hpp"
#include "envelope.hpp"

namespace inswb::report::detail {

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
