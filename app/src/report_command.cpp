// `inswb report DIR [-o DIR/report.pdf]`: the PDF and DIR/figures/*.png from the result files
// (docs/report.md), headless.
#include <chrono>
#include <cstdio>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "report_module.hpp"

namespace inswb::app::detail {
namespace {

struct ReportArgs {
  std::string dir, pdf, backend = "auto", device, serial;
  int dpi = 150;
};

int run(const ReportArgs& a, std::ostream& out) {
  report::ReportOptions o;
  o.dir = a.dir;
  o.pdf = a.pdf;
  o.backend = a.backend;
  o.device = a.device;
  o.serial = a.serial;
  if (a.dpi < 72 || a.dpi > 300) throw InputError("--dpi must lie in 72..300");
  o.dpi = a.dpi;
  o.version = version();
  o.sha256 = [](const std::filesystem::path& p) { return sha256_file(p); };
  const auto t0 = std::chrono::steady_clock::now();
  const report::ReportSummary s = build_report_with_module(o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& m : s.missing) out << "left out: " << m << '\n';
  char b[200];
  std::snprintf(b, sizeof b, "report: %zu figures, %d pages in %.1f s -> ", s.figures.size(), s.pages, seconds);
  out << b << s.pdf.string() << " and " << s.html.filename().string() << " (figures in " << s.figures_dir.string()
      << ")\n";
  return kExitOk;
}

}  // namespace

Runner add_report_command(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "PDF report, self-contained HTML page and PNG figures from the result files of a folder, with no display needed");
  cmd->add_option("DIR", a->dir, "folder with the result files")->required();
  cmd->add_option("-o,--output", a->pdf, "PDF file (default DIR/report.pdf; the HTML page beside it, same name .html)");
  cmd->add_option("--backend", a->backend, "auto (X when DISPLAY is set, else EGL), egl, x");
  cmd->add_option("--device", a->device, "device name for the title page (default: the profile the results name)");
  cmd->add_option("--serial", a->serial, "serial number for the title page");
  cmd->add_option("--dpi", a->dpi, "figure resolution (default 150)");
  return [a](std::ostream& out, std::ostream&) { return run(*a, out); };
}

}  // namespace inswb::app::detail
