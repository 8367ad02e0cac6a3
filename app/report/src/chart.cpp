#include "chart.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <inswb/devices/cancel.hpp>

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
    : window_(make_offscreen_window(w, h, backend)), scale_(dpi / 100.0) {}

void ChartRenderer::render(const ChartSpec& spec, const std::filesystem::path& png) {
  throw_if_cancelled();  // a Ctrl-C stops the report within a figure, not after all of them
  window_->GetRenderers()->RemoveAllItems();
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1.0, 1.0, 1.0);
  window_->AddRenderer(ren);
  vtkNew<vtkContextActor> actor;
  ren->AddActor(actor);
  vtkNew<vtkChartXY> chart;
  actor->GetScene()->AddItem(chart);
  chart->SetTitle(spec.title);
  font(chart->GetTitleProperties(), 15 * scale_);
  chart->GetTitleProperties()->BoldOn();
  const std::pair<int, const std::string*> axes[] = {{vtkAxis::BOTTOM, &spec.x_label}, {vtkAxis::LEFT, &spec.y_label}};
  for (const auto& [which, label] : axes) {
    vtkAxis* ax = chart->GetAxis(which);
    ax->SetTitle(*label);
    font(ax->GetTitleProperties(), 13 * scale_);
    font(ax->GetLabelProperties(), 11 * scale_);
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
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("inswb:x");  // never a legend entry: a series named "x" must not clash with it
    ys->SetName(s.name.empty() ? " " : s.name.c_str());
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if ((spec.log_x && s.x[i] <= 0.0) || (spec.log_y && s.y[i] <= 0.0)) continue;
      xs->InsertNextValue(s.x[i]);
      ys->InsertNextValue(s.y[i]);
    }
    if (xs->GetNumberOfTuples() == 0) continue;
    table->AddColumn(xs);
    table->AddColumn(ys);
    vtkPlot* plot = chart->AddPlot(s.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.color[0], s.color[1], s.color[2], 255);
    plot->SetWidth(static_cast<float>(s.width * scale_));
    if (s.dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
    if (s.points)
      if (auto* pts = vtkPlotPoints::SafeDownCast(plot)) {
        pts->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        pts->SetMarkerSize(static_cast<float>(7 * scale_));
      }
    plot->SetLabel(s.name.empty() ? " " : s.name);
    plot->SetLegendVisibility(!s.name.empty());
    legend = legend || !s.name.empty();
  }
  chart->SetShowLegend(legend);
  if (legend) {
    font(chart->GetLegend()->GetLabelProperties(), 11 * scale_);
    using L = ChartSpec::Legend;
    chart->GetLegend()->SetHorizontalAlignment(spec.legend == L::kBottomLeft ? vtkChartLegend::LEFT
                                                                             : vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(spec.legend == L::kTopRight      ? vtkChartLegend::TOP
                                             : spec.legend == L::kCenterRight ? vtkChartLegend::CENTER
                                                                              : vtkChartLegend::BOTTOM);
  }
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
