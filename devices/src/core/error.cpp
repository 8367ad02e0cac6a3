#include <inswb/devices/error.hpp>

namespace inswb {
namespace {
std::string located(const std::string& file, long line, long column, const std::string& reason) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (column > 0) where += ":" + std::to_string(column);
  // A message quotes the input, and input can be anything (a 200 MB line): keep it readable.
  constexpr std::size_t kMaxReason = 1200;
  const std::string r = reason.size() <= kMaxReason ? reason : reason.substr(0, kMaxReason) + "... (message cut)";
  return where.empty() ? r : where + ": " + r;
}
}  // namespace

InputError::InputError(const std::string& file, long line, long column, const std::string& reason)
    : std::runtime_error(located(file, line, column, reason)),
      file_(file),
      reason_(reason),
      line_(line),
      column_(column) {}

InputError::InputError(const std::string& reason) : std::runtime_error(located("", 0, 0, reason)), reason_(reason) {}

}  // namespace inswb
