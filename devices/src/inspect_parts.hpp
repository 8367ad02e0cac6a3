#pragma once
// Private: the parts of `inspect`, one per concern.
#include <inswb/devices/inspect.hpp>

namespace inswb::detail {

void check_timing(const ImuLog& log, const std::vector<LogAnomaly>& anomalies, const InspectOptions& o,
                  InspectReport& r);
void check_channels(const ImuLog& log, const InspectOptions& o, double median_dt, InspectReport& r);
/// Static/moving stretches and the magnitudes at rest against gravity and Earth rate.
void check_rest(const ImuLog& log, const InspectOptions& o, double median_dt, InspectReport& r);

}  // namespace inswb::detail
