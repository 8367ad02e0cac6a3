#include "report_module.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace inswb::app::detail {
namespace {

using AbiFn = int (*)();
using BuildFn = void (*)(const report::ReportOptions&, report::ReportSummary&);

constexpr const char* kModuleName = "inswb_report.so";

// Beside the running executable first: a build folder or a copied tree keeps the two together.
std::filesystem::path module_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path beside = exe.parent_path() / kModuleName;
    if (std::filesystem::exists(beside, ec)) return beside;
  }
  return INSWB_REPORT_MODULE;  // this build's, for test_app and the benches in build/tests
}

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error("the report module " + path.string() + " " + why + " (rebuild: cmake --build build)");
}

BuildFn load() {
  const std::filesystem::path path = module_path();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) refuse(path, "is missing");
  // RTLD_NOW: a missing symbol is said here, not in the middle of a figure.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) refuse(path, std::string("cannot be loaded: ") + ::dlerror());
  const auto abi = reinterpret_cast<AbiFn>(::dlsym(handle, "inswb_report_abi"));
  const auto build = reinterpret_cast<BuildFn>(::dlsym(handle, "inswb_report_build"));
  if (!abi || !build) refuse(path, "has no inswb_report_abi or inswb_report_build");
  if (abi() != report::kModuleAbi)
    refuse(path, "is from another build (interface " + std::to_string(abi()) + ", this inswb needs " +
                     std::to_string(report::kModuleAbi) + ")");
  return build;
}

}  // namespace

report::ReportSummary build_report_with_module(const report::ReportOptions& options) {
  static const BuildFn build = load();  // a failed load throws and is tried again by the next call
  report::ReportSummary summary;
  build(options, summary);
  return summary;
}

}  // namespace inswb::app::detail
