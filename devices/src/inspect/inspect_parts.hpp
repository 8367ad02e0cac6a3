#pragma once
// Private: the parts of `inspect`, one per concern. They read the samples through a view, so
// that a memory-mapped log is checked where it lies and a log in memory is never copied.
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <optional>

namespace inswb::detail {

/// The samples and the facts about the log that a view does not carry.
struct CheckedLog {
  LogView view;
  std::optional<Geodetic> site;
  std::size_t device_flagged = 0;
  bool has_gyro() const { return view.has(Channel::kGx) && view.has(Channel::kGy) && view.has(Channel::kGz); }
  bool has_accel() const { return view.has(Channel::kAx) && view.has(Channel::kAy) && view.has(Channel::kAz); }
  /// After a pass over samples [begin, end) of every array: a mapped log drops those pages.
  void done_with(std::size_t begin, std::size_t end) const;
};

void check_timing(const CheckedLog& log, const std::vector<LogAnomaly>& anomalies, const InspectOptions& o,
                  InspectReport& r);
void check_channels(const CheckedLog& log, const InspectOptions& o, double median_dt, InspectReport& r);
/// Static/moving stretches and the magnitudes at rest against gravity and Earth rate.
void check_rest(const CheckedLog& log, const InspectOptions& o, double median_dt, InspectReport& r);

}  // namespace inswb::detail
