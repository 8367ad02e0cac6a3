#pragma once
// Private: the appendix (docs/report.md "Appendix"): the files with their SHA-256, and the options
// every stage ran with, as tables.
#include <functional>
#include <string>

#include "document.hpp"
#include "results.hpp"

namespace inswb::report::detail {

struct AppendixInfo {
  std::string version, backend;
  int dpi = 0;
  std::function<std::string(const std::filesystem::path&)> sha256;  // of the result files
};

void appendix(Document& doc, const Results& results, const AppendixInfo& info);

}  // namespace inswb::report::detail
