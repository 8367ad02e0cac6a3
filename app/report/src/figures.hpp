#pragma once
// Private: the report's figures (docs/report.md), each from the result files only.
#include <filesystem>
#include <string>
#include <vector>

#include "chart.hpp"
#include "results.hpp"

namespace inswb::report::detail {

struct Figure {
  Figure() = default;
  Figure(std::string section_, std::filesystem::path png_, std::string caption_)
      : section(std::move(section_)), png(std::move(png_)), caption(std::move(caption_)) {}
  std::string section;  // "characterization", "calibration", "alignment", "log", "history", "thermal:SENSOR", ...
  std::filesystem::path png;
  std::string caption;
  std::vector<ChartSpec> charts;  // what the PNG shows, for the interactive HTML (one, or a grid's panels)
  int columns = 1;                // the grid's panels to a row
};

/// Renders every figure the results allow into `figures_dir`; returns them in report order.
std::vector<Figure> render_figures(const Results& results, ChartRenderer& renderer,
                                   const std::filesystem::path& figures_dir);

}  // namespace inswb::report::detail
