#include <inswb/devices/error.hpp>

namespace inswb {
namespace {
std::string located(const std::string& file, long line, long column, const std::string& reason) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (column > 0) where += ":" + std::to_string(column);
  return where.empty() ? reason : where + ": " + reason;
}
}  // namespace

InputError::InputError(const std::string& file, long line, long column, const std::string& reason)
    : std::runtime_error(located(file, line, column, reason)), file_(file), line_(line),
      column_(column) {}

}  // namespace inswb
