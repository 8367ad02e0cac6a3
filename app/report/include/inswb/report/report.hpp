#pragma once
// The characterization report (docs/report.md): figures rendered off-screen by VTK into PNGs, and
// one multi-page PDF composed with cairo, from the result files of a folder only. The code is a
// module (inswb_report.so) that `inswb report` loads: app/src/report_module.hpp.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace inswb::report {

struct ReportOptions {
  std::filesystem::path dir;     // the result files
  std::filesystem::path pdf;     // default dir/report.pdf
  std::string backend = "auto";  // auto (X when DISPLAY is set, else EGL), egl, x
  std::string device, serial;    // for the title page; default from the results' provenance
  int dpi = 150;                 // figures: A4-width rasters at this resolution
  std::string version;           // inswb's, for the title page
  std::function<std::string(const std::filesystem::path&)> sha256;  // of the result files
};

struct ReportSummary {
  std::filesystem::path pdf;
  std::filesystem::path html;  // beside the PDF, its stem: one self-contained page
  std::vector<std::filesystem::path> figures;
  std::filesystem::path figures_dir;  // beside the PDF
  std::vector<std::string> sections;  // present
  std::vector<std::string> missing;   // sections left out, with the file they need
  int pages = 0;
};

/// Raised whenever ReportOptions or ReportSummary change: a module built from other sources than
/// the executable that loads it is refused instead of being called with the wrong layout.
inline constexpr int kModuleAbi = 2;

/// InputError (devices/error.hpp) for a folder without any result file or a malformed one;
/// the PDF, the HTML page and the PNGs are written to temporary names and renamed into place.
ReportSummary build_report(const ReportOptions& options);

}  // namespace inswb::report
