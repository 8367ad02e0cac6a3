#pragma once
// Private: one chart (vtkChartXY) rendered into the shared off-screen window and written as PNG.
// Every text property uses DejaVu Sans from a file, so σ, τ, °, √ render (VTK's built-in face
// draws '[' as '(' and has no Greek); pen widths scale with the resolution.
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace inswb::report::detail {

struct Series {
  std::string name;          // legend entry; empty: not in the legend
  std::vector<double> x, y;  // NaN points are dropped (and non-positive ones on log axes)
  std::array<unsigned char, 3> color{0, 0, 0};
  double width = 2.0;  // at 100 dpi
  bool dashed = false;
  bool points = false;  // markers instead of a line
};

struct ChartSpec {
  enum class Legend { kTopRight, kBottomLeft, kCenterRight, kBottomRight };
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  Legend legend = Legend::kTopRight;  // where the curves leave room
  double x_min = 0.0, x_max = 0.0;    // a fixed x range when x_max > x_min
  double y_min = 0.0, y_max = 0.0;    // a fixed y range when y_max > y_min (room for the legend)
  std::vector<Series> series;
};

class ChartRenderer {
 public:
  ChartRenderer(int width_px, int height_px, int dpi, const std::string& backend);
  /// Renders and writes the PNG (to a temporary name, renamed into place).
  void render(const ChartSpec& spec, const std::filesystem::path& png);

 private:
  vtkSmartPointer<vtkRenderWindow> window_;
  double scale_;
};

/// Distinct colours for up to six series.
std::array<unsigned char, 3> palette(int i);

}  // namespace inswb::report::detail
