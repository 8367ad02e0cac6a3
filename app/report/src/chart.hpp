#pragma once
// Private: one chart (vtkChartXY), or a grid of them, rendered into the shared off-screen window
// and written as PNG.
// Every text property uses DejaVu Sans from a file, so σ, τ, °, √ render (VTK's built-in face
// draws '[' as '(' and has no Greek); pen widths scale with the resolution.
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace inswb::report::detail {

struct Series {
  std::string name;          // legend entry; empty: not in the legend
  std::vector<double> x, y;  // NaN points are dropped (and non-positive ones on log axes)
  std::array<unsigned char, 3> color{0, 0, 0};
  double width = 2.0;  // at 100 dpi
  bool dashed = false;
  bool points = false;            // markers instead of a line
  bool segments = false;          // a line of separate segments, one per pair of points (error bars)
  std::vector<double> y_upper{};  // non-empty: a band filled between y and y_upper (light, behind the lines)
  enum class Marker { kCircle, kDiamond } marker = Marker::kCircle;
  double marker_size = 7.0;  // at 100 dpi
};

struct ChartSpec {
  enum class Legend { kTopRight, kBottomLeft, kCenterRight, kBottomRight };
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  Legend legend = Legend::kTopRight;  // where the curves leave room
  double x_min = 0.0, x_max = 0.0;    // a fixed x range when x_max > x_min
  double y_min = 0.0, y_max = 0.0;    // a fixed y range when y_max > y_min (room for the legend)
  double text_scale = 1.0;            // smaller text for the small charts of a grid
  std::vector<Series> series;
};

class ChartRenderer {
 public:
  ChartRenderer(int width_px, int height_px, int dpi, const std::string& backend);
  /// Renders and writes the PNG (to a temporary name, renamed into place).
  void render(const ChartSpec& spec, const std::filesystem::path& png);
  /// Several charts in one PNG, `columns` to a row, each row `row_height_px` tall (the window's
  /// height when 0): the PNG is as wide as the window and as tall as its rows.
  void render_grid(const std::vector<ChartSpec>& panels, int columns, const std::filesystem::path& png,
                   int row_height_px = 0);
  int height() const { return height_; }
  /// What was rendered into `png` (its panels and their columns), for the interactive HTML;
  /// nullptr when nothing was.
  const std::pair<std::vector<ChartSpec>, int>* drawn(const std::filesystem::path& png) const;

 private:
  std::map<std::filesystem::path, std::pair<std::vector<ChartSpec>, int>> drawn_;
  void write_png(const std::filesystem::path& png);
  vtkSmartPointer<vtkRenderWindow> window_;
  int width_, height_;
  double scale_;
};

/// Distinct colours for up to six series.
std::array<unsigned char, 3> palette(int i);

}  // namespace inswb::report::detail
