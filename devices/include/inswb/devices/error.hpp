#pragma once
// The project's exception types. Library code throws them for bad external input; only app/ catches
// them, prints the message and maps it to an exit code (docs/cli.md).
#include <stdexcept>
#include <string>

namespace inswb {

/// Bad external input (unreadable or malformed file, unknown key, wrong unit). The message reads
/// "file:line:column: reason"; line and column are 0 when they do not apply.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, long line, long column, const std::string& reason);
  explicit InputError(const std::string& reason);
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  long column() const { return column_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, reason_;
  long line_ = 0;
  long column_ = 0;
};

/// The input is well formed but cannot support what was asked (too short, not observable).
class InsufficientDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace inswb
