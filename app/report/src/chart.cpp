#include "chart.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <inswb/devices/cancel.hpp>

#include "envelope.hpp"
#include "offscreen.hpp"

namespace inswb::report::detail {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // fonts-dejavu-core

void font(vtkTextProperty* p, double size) {
  p->SetFontFamily(VTK_FONT_FILE);
  p->SetFontFile(kFont);
  p->SetFontSize(static_cast<int>(std::lround(size)));
  p->SetColor(0.1, 0.1, 0.1);
}

}  // namespace

std::array<unsigned char, 3> palette(int i) {
  static const std::array<unsigned char, 3> kColors[] = {{31, 119, 180},  {214, 39, 40},  {44, 160, 44},
                                                         {148, 103, 189}, {255, 127, 14}, {23, 190, 207}};
  return kColors[i % 6];
}

ChartRenderer::ChartRenderer(int w, int h, int dpi, const std::string& backend)
    : window_(make_offscreen_window(w, h, backend)), width_(w), height_(h), scale_(dpi / 100.0) {
  // No multisampling: llvmpipe spent 55 % of the demo report's time resolving 8 samples per pixel
  // (3.7 s against 1.7 s); at 150 dpi the lines print as smooth, and FXAA cost 0.8 s more.
  window_->SetMultiSamples(0);
}

namespace {

vtkSmartPointer<vtkTable> table_of(const ChartSpec& spec, const Series& s) {
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys, ups;
  xs->SetName("inswb:x");  // never a legend entry: a series named "x" must not clash with it
  ys->SetName(s.name.empty() ? " " : s.name.c_str());
  ups->SetName("inswb:upper");
  const bool band = !s.y_upper.empty();
  const std::size_t n = std::min(s.x.size(), s.y.size());
  // A long line of increasing x is drawn through its envelope: the same pixels, a fraction of the work.
  std::vector<std::size_t> keep;
  if (n > kFigureMaxPoints && !s.points && !s.segments && std::is_sorted(s.x.begin(), s.x.begin() + n))
    keep = envelope_indices(n,
                            band && s.y_upper.size() >= n ? std::vector<std::vector<double>>{s.y, s.y_upper}
                                                          : std::vector<std::vector<double>>{s.y},
                            kFigureMaxPoints);
  for (std::size_t k = 0; k < (keep.empty() ? n : keep.size()); ++k) {
    const std::size_t i = keep.empty() ? k : keep[k];
    const double up = band && i < s.y_upper.size() ? s.y_upper[i] : s.y[i];
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(up)) continue;
    if ((spec.log_x && s.x[i] <= 0.0) || (spec.log_y && (s.y[i] <= 0.0 || up <= 0.0))) continue;
    xs->InsertNextValue(s.x[i]);
    ys->InsertNextValue(s.y[i]);
    ups->InsertNextValue(up);
  }
  table->AddColumn(xs);
  table->AddColumn(ys);
  if (band) table->AddColumn(ups);
  return table;
}

int marker_style(Series::Marker m) {
  return m == Series::Marker::kDiamond ? vtkPlotPoints::DIAMOND : vtkPlotPoints::CIRCLE;
}

// Whether the series had a point to draw.
bool add_series(vtkChartXY* chart, const ChartSpec& spec, const Series& s, double scale) {
  const vtkSmartPointer<vtkTable> table = table_of(spec, s);
  // A line needs two points (VTK says so on stderr otherwise); a lone point of a line, left by the
  // log axis or a term the data cannot resolve, draws nothing.
  if (table->GetNumberOfRows() == 0 || (!s.points && table->GetNumberOfRows() < 2)) return false;
  vtkPlot* plot = nullptr;
  if (!s.y_upper.empty()) {  // drawn in the order added: a band comes first, behind its curve
    plot = chart->AddPlot(vtkChart::AREA);
    plot->SetInputData(table);
    plot->SetInputArray(0, "inswb:x");
    plot->SetInputArray(1, s.name.empty() ? " " : s.name);
    plot->SetInputArray(2, "inswb:upper");
    plot->GetBrush()->SetColor(s.color[0], s.color[1], s.color[2], 70);
    plot->GetPen()->SetLineType(vtkPen::NO_PEN);
  } else {
    plot = chart->AddPlot(s.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.color[0], s.color[1], s.color[2], 255);
    plot->SetWidth(static_cast<float>(s.width * scale));
    if (s.dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
    if (s.segments)
      if (auto* line = vtkPlotLine::SafeDownCast(plot)) line->SetPolyLine(false);
    if (s.points)
      if (auto* pts = vtkPlotPoints::SafeDownCast(plot)) {
        pts->SetMarkerStyle(marker_style(s.marker));
        pts->SetMarkerSize(static_cast<float>(s.marker_size * scale));
      }
  }
  plot->SetLabel(s.name.empty() ? " " : s.name);
  plot->SetLegendVisibility(!s.name.empty());
  return true;
}

// One chart filling the scene.
void add_chart(vtkContextScene* scene, const ChartSpec& spec, double scale) {
  vtkNew<vtkChartXY> chart;
  scene->AddItem(chart);
  const double ts = scale * spec.text_scale;
  chart->SetTitle(spec.title);
  font(chart->GetTitleProperties(), 15 * ts);
  chart->GetTitleProperties()->BoldOn();
  const std::pair<int, const std::string*> axes[] = {{vtkAxis::BOTTOM, &spec.x_label}, {vtkAxis::LEFT, &spec.y_label}};
  for (const auto& [which, label] : axes) {
    vtkAxis* ax = chart->GetAxis(which);
    ax->SetTitle(*label);
    font(ax->GetTitleProperties(), 13 * ts);
    font(ax->GetLabelProperties(), 11 * ts);
    ax->SetGridVisible(true);
    ax->SetLogScale(which == vtkAxis::BOTTOM ? spec.log_x : spec.log_y);
    ax->GetGridPen()->SetColor(210, 210, 210);
    const bool bottom = which == vtkAxis::BOTTOM;
    const double lo = bottom ? spec.x_min : spec.y_min, hi = bottom ? spec.x_max : spec.y_max;
    if (hi > lo) {
      ax->SetBehavior(vtkAxis::FIXED);
      ax->SetRange(lo, hi);
    }
  }
  bool legend = false;
  for (const Series& s : spec.series) {
    const bool drawn = add_series(chart, spec, s, scale);
    legend = legend || (drawn && !s.name.empty());
  }
  chart->SetShowLegend(legend);
  if (legend) {
    font(chart->GetLegend()->GetLabelProperties(), 11 * ts);
    using L = ChartSpec::Legend;
    chart->GetLegend()->SetHorizontalAlignment(spec.legend == L::kBottomLeft ? vtkChartLegend::LEFT
                                                                             : vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(spec.legend == L::kTopRight      ? vtkChartLegend::TOP
                                             : spec.legend == L::kCenterRight ? vtkChartLegend::CENTER
                                                                              : vtkChartLegend::BOTTOM);
  }
}

}  // namespace

void ChartRenderer::render(const ChartSpec& spec, const std::filesystem::path& png) {
  throw_if_cancelled();  // a Ctrl-C stops the report within a figure, not after all of them
  window_->GetRenderers()->RemoveAllItems();
  window_->SetSize(width_, height_);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1.0, 1.0, 1.0);
  window_->AddRenderer(ren);
  vtkNew<vtkContextActor> actor;
  ren->AddActor(actor);
  add_chart(actor->GetScene(), spec, scale_);
  write_png(png);
  drawn_[png] = {{spec}, 1};
}

void ChartRenderer::render_grid(const std::vector<ChartSpec>& panels, int columns, const std::filesystem::path& png,
                                int row_height_px) {
  throw_if_cancelled();
  const int cols = std::max(1, columns);
  const int rows = std::max(
      1, static_cast<int>((panels.size() + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols)));
  const int row_h = row_height_px > 0 ? row_height_px : height_;
  window_->GetRenderers()->RemoveAllItems();
  window_->SetSize(width_, rows * row_h);
  // A renderer per chart, each in its viewport, so that every chart lays itself out as a figure
  // of its own does.
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int row = static_cast<int>(i) / cols, col = static_cast<int>(i) % cols;
    vtkNew<vtkRenderer> ren;
    ren->SetBackground(1.0, 1.0, 1.0);
    ren->SetViewport(static_cast<double>(col) / cols, 1.0 - static_cast<double>(row + 1) / rows,
                     static_cast<double>(col + 1) / cols, 1.0 - static_cast<double>(row) / rows);
    window_->AddRenderer(ren);
    vtkNew<vtkContextActor> actor;
    ren->AddActor(actor);
    add_chart(actor->GetScene(), panels[i], scale_);
  }
  write_png(png);
  window_->SetSize(width_, height_);
  drawn_[png] = {panels, cols};
}

const std::pair<std::vector<ChartSpec>, int>* ChartRenderer::drawn(const std::filesystem::path& png) const {
  const auto it = drawn_.find(png);
  return it == drawn_.end() ? nullptr : &it->second;
}

void ChartRenderer::write_png(const std::filesystem::path& png) {
  window_->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window_);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  const std::filesystem::path tmp = png.string() + ".tmp";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.string().c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0) throw std::runtime_error("cannot write " + png.string());
  std::filesystem::rename(tmp, png);
}

}  // namespace inswb::report::detail
