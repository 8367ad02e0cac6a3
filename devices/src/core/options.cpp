#include <cmath>
#include <inswb/devices/options.hpp>
#include <sstream>

namespace inswb {

Validation check_range(const char* option, double v, double lo, double hi, bool lo_inclusive) {
  if (std::isfinite(v) && (lo_inclusive ? v >= lo : v > lo) && v <= hi) return std::nullopt;
  std::ostringstream why;
  why << "must lie in " << (lo_inclusive ? "[" : "(") << lo << ", " << hi << "] (got " << v << ")";
  return OptionProblem{option, why.str()};
}

}  // namespace inswb
