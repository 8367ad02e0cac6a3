#pragma once
// The report module (app/report, docs/report.md): loaded on first use, never unloaded (VTK keeps
// process-wide state), so every other command starts without VTK, cairo and EGL.
#include <inswb/report/report.hpp>

namespace inswb::app::detail {

/// report::build_report through the module beside the executable (or, for a test or a bench in
/// another folder of the build, the module this build made). std::runtime_error naming the file
/// and the loader's reason when it is missing or from another build.
report::ReportSummary build_report_with_module(const report::ReportOptions& options);

}  // namespace inswb::app::detail
