#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>
#include <inswb/report/report.hpp>

#include "appendix.hpp"
#include "chart.hpp"
#include "figures.hpp"
#include "html.hpp"
#include "pdf.hpp"
#include "results.hpp"
#include "sections.hpp"
#include "thermal_pages.hpp"
#include "verdict_page.hpp"

namespace inswb::report {
namespace {

using detail::Document;
using detail::Documents;
using detail::PdfDocument;
using detail::Results;

bool has_history(const Results& r) {
  return r.history && r.history->contains("sessions") && r.history->at("sessions").size() >= 2;
}

}  // namespace

namespace {

// A folder removed on destruction unless released: the figures are staged beside their final
// place and appear only with a finished PDF.
struct StagedFolder {
  std::filesystem::path path;
  bool keep = false;
  ~StagedFolder() {
    std::error_code ec;
    if (!keep) std::filesystem::remove_all(path, ec);
  }
};

// Moves the figures this report made into `final_dir`, each renamed over its older self: the
// folder may hold the user's own files (`-o OTHER/x.pdf` puts the figures in OTHER/figures), and
// they stay.
void install_figures(const std::vector<detail::Figure>& figs, const std::filesystem::path& final_dir) {
  std::error_code ec;
  std::filesystem::create_directories(final_dir, ec);
  if (!std::filesystem::is_directory(final_dir))
    throw InputError(final_dir.string(), 0, 0,
                     "cannot hold the report's figures (" + (ec ? ec.message() : std::string("not a folder")) + ")");
  for (const auto& fig : figs) std::filesystem::rename(fig.png, final_dir / fig.png.filename());
}

}  // namespace

namespace {

// Every page, written once into `doc`: the verdict first, the sections, the appendix last.
void write_report(Document& doc, const Results& r, const ReportOptions& o, const ReportSummary& out,
                  const std::vector<detail::Figure>& figs) {
  detail::verdict_page(doc, r, detail::unit_info(r, o.serial, o.device), out.missing);
  const auto figures_of = [&](const char* sec) {
    for (const auto& fig : figs)
      if (fig.section == sec) doc.figure(fig);
  };
  if (r.accel || r.gyro) {
    doc.new_page();
    if (r.accel) detail::calibration_section(doc, *r.accel, false);
    if (r.gyro) detail::calibration_section(doc, *r.gyro, true);
    figures_of("calibration");
  }
  if (r.noise) {
    doc.new_page();
    detail::noise_section(doc, *r.noise);
    figures_of("characterization");
  }
  if (r.alignment || r.preprocessing) doc.new_page();
  if (r.alignment) detail::alignment_section(doc, *r.alignment);
  if (r.alignment || r.preprocessing) figures_of("alignment");
  if (r.inspect) {
    doc.heading("The log");
    figures_of("log");
  }
  if (has_history(r)) {
    doc.new_page();
    detail::history_section(doc, *r.history);
    figures_of("history");
  }
  if (r.thermal) detail::thermal_section(doc, *r.thermal, figs);
  detail::appendix(doc, r, {o.version, o.backend, o.dpi, o.sha256});
}

}  // namespace

ReportSummary build_report(const ReportOptions& o) {
  if (o.backend != "auto" && o.backend != "egl" && o.backend != "x")
    throw InputError("--backend '" + o.backend + "' is not one of: auto, egl, x");
  const Results r = detail::load_results(o.dir);
  ReportSummary out;
  out.pdf = o.pdf.empty() ? o.dir / "report.pdf" : o.pdf;
  // Everything the report writes lands beside the PDF: the results folder may be read-only.
  const std::filesystem::path out_dir = out.pdf.has_parent_path() ? out.pdf.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(out_dir, ec))
    throw InputError(out.pdf.string(), 0, 0, "the folder of the report does not exist");
  if (std::filesystem::is_directory(out.pdf, ec))
    throw InputError(out.pdf.string(), 0, 0, "is a folder: give the PDF's file name");
  const std::string ext = out.pdf.extension().string();
  if (ext == ".html" || ext == ".htm")
    throw InputError(out.pdf.string(), 0, 0, "-o names the PDF: the HTML page is written beside it (same name, .html)");
  const std::filesystem::path html = std::filesystem::path(out.pdf).replace_extension(".html");
  if (std::filesystem::is_directory(html, ec))
    throw InputError(html.string(), 0, 0, "is a folder: the report's HTML page goes into a file of that name");
  for (const auto& file : r.files)
    for (const auto& ours : {out.pdf, html})
      if (std::filesystem::exists(ours, ec) && std::filesystem::equivalent(file, ours, ec))
        throw InputError(ours.string(), 0, 0, "is a result file the report reads: give -o another name");
  out.figures_dir = out_dir / "figures";
  if (std::filesystem::exists(out.figures_dir, ec) && !std::filesystem::is_directory(out.figures_dir, ec))
    throw InputError(out.figures_dir.string(), 0, 0, "is a file: the report's figures go into a folder of that name");
  StagedFolder staged{out_dir / (".figures.inswb-tmp-" + std::to_string(::getpid()))};
  std::filesystem::remove_all(staged.path, ec);
  if (!std::filesystem::create_directory(staged.path, ec))
    throw InputError(out_dir.string(), 0, 0,
                     "cannot write the report here (" + ec.message() + "): give -o in a writable folder");
  const auto section = [&](bool have, const char* name, const char* needs) {
    (have ? out.sections : out.missing).push_back(have ? std::string(name) : std::string(name) + " (" + needs + ")");
  };
  section(r.accel.has_value(), "accelerometer calibration", "accel_calibration.json");
  section(r.gyro.has_value(), "gyro calibration", "gyro_calibration.json");
  section(r.noise.has_value(), "Allan characterization", "noise.json");
  section(r.alignment.has_value() && r.alignment_csv.has_value(), "alignment", "alignment.json and alignment.csv");
  section(r.preprocessing.has_value(), "preprocessing", "preprocessing.csv");
  section(r.inspect.has_value(), "log inspection", "inspect.json");
  if (has_history(r)) out.sections.push_back("unit history");    // optional: a folder without a history lacks nothing
  if (r.thermal) out.sections.push_back("thermal calibration");  // optional too: a lab procedure of its own

  const int width = static_cast<int>(std::lround(7.2 * o.dpi)), height = static_cast<int>(std::lround(4.3 * o.dpi));
  detail::ChartRenderer renderer(width, height, o.dpi, o.backend);
  const std::vector<detail::Figure> figs = detail::render_figures(r, renderer, staged.path);

  out.html = std::filesystem::path(out.pdf).replace_extension(".html");
  const std::filesystem::path tmp = out.pdf.string() + ".inswb-tmp", tmp_html = out.html.string() + ".inswb-tmp";
  // A failed composition leaves no half-written PDF or page behind.
  struct RemoveUnlessRenamed {
    const std::filesystem::path& path;
    bool keep = false;
    ~RemoveUnlessRenamed() {
      std::error_code ec;
      if (!keep) std::filesystem::remove(path, ec);
    }
  } guard{tmp}, guard_html{tmp_html};
  {
    PdfDocument pdf(tmp);
    detail::HtmlDocument html("INS characterization report: " + detail::unit_info(r, o.serial, o.device).serial);
    Documents doc({&pdf, &html});
    write_report(doc, r, o, out, figs);
    out.pages = pdf.finish();
    html.write(tmp_html);
  }
  throw_if_cancelled();
  install_figures(figs, out.figures_dir);
  std::filesystem::rename(tmp, out.pdf);
  guard.keep = true;
  std::filesystem::rename(tmp_html, out.html);
  guard_html.keep = true;
  for (const auto& fig : figs) out.figures.push_back(out.figures_dir / fig.png.filename());
  return out;
}

}  // namespace inswb::report
