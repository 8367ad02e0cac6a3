#pragma once
// Private helpers shared by the YAML parsers.
#include <initializer_list>
#include <utility>

#include <inswb/devices/imu_log.hpp>

#include "strict_yaml.hpp"

namespace inswb::app::detail {

/// rate | increment | counts.
Signal parse_signal(const StrictMap& m, const char* key, Signal fallback);
/// The value of whichever one of the keys is present, times its factor to SI; two present is
/// an error, none gives `fallback`. Negative values are errors.
double one_of(const StrictMap& m, std::initializer_list<std::pair<const char*, double>> keys_and_factors, double fallback);

}  // namespace inswb::app::detail
