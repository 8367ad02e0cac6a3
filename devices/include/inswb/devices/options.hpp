#pragma once
// Every Options struct validates itself: `validate()` returns the first problem, naming the field
// as the library spells it ("coarse.window_s"); the CLI maps the field to its flag, tests call it
// directly. Absent means valid.
#include <optional>
#include <string>

namespace inswb {

struct OptionProblem {
  std::string option;  // the field, e.g. "coarse.window_s"
  std::string reason;  // e.g. "must be positive (got -1)"
};
using Validation = std::optional<OptionProblem>;

/// A problem unless `value` is finite and lies in (lo, hi] ([lo, hi] with `lo_inclusive`).
Validation check_range(const char* option, double value, double lo, double hi, bool lo_inclusive = false);

}  // namespace inswb
