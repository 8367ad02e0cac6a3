// The entry point of the report module (docs/report.md "A module loaded by `inswb report`"): the
// executable finds it with dlsym, so VTK and cairo are loaded only by the command that renders.
#include <inswb/report/report.hpp>

extern "C" {

__attribute__((visibility("default"))) int inswb_report_abi() { return inswb::report::kModuleAbi; }

// Exceptions (InputError, Cancelled) pass through to the command, which maps them to exit codes.
__attribute__((visibility("default"))) void inswb_report_build(const inswb::report::ReportOptions& options,
                                                               inswb::report::ReportSummary& summary) {
  summary = inswb::report::build_report(options);
}

}  // extern "C"
