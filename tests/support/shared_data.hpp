#pragma once
// Access to ../shared/data (real recordings, read in place). A test that needs a missing file
// skips with a message, except under CI=true, where it fails (DESIGN "Real data").
#include <filesystem>
#include <string>

namespace inswb::testsupport {

std::filesystem::path shared_data_dir();
std::filesystem::path source_dir();
/// The path of a file under shared/data, or "" after GTEST_SKIP / ADD_FAILURE.
/// Use as: auto p = shared_data("calib/x"); if (p.empty()) return;
std::filesystem::path shared_data_or_skip(const std::string& relative);
/// A fresh, empty temporary folder for one test.
std::filesystem::path temp_dir(const std::string& name);
/// Writes text to a file (test inputs).
void write_text(const std::filesystem::path& path, const std::string& text);
/// The whole file as bytes ("" when it cannot be read).
std::string slurp(const std::filesystem::path& path);
/// How often `what` occurs in `text` (overlapping occurrences too).
std::size_t count(const std::string& text, const std::string& what);

}  // namespace inswb::testsupport

// Must be a macro: GTEST_SKIP only returns from the test body itself.
#define INSWB_SHARED_DATA_OR_SKIP(var, relative)                                          \
  const std::filesystem::path var = ::inswb::testsupport::shared_data_dir() / (relative); \
  if (!std::filesystem::exists(var)) {                                                    \
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true") {            \
      FAIL() << "missing real data under CI=true: " << var;                               \
    }                                                                                     \
    GTEST_SKIP() << "real data not found (put shared/ beside the repository): " << var;   \
  }
