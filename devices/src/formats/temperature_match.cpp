#include "temperature_match.hpp"

#include <algorithm>
#include <cstdio>

namespace inswb::detail {
namespace {

double held_s(std::int64_t a_ns, std::int64_t b_ns) { return static_cast<double>(b_ns - a_ns) * 1e-9; }

}  // namespace

std::string match_temperature(ImuLog& log, std::vector<TemperatureReading>& readings, const std::string& topic) {
  if (log.size() == 0) return {};
  if (readings.empty()) return "temperature topic '" + topic + "' holds no message: the log has no temperature channel";
  std::size_t backwards = 0;
  for (std::size_t i = 1; i < readings.size(); ++i) backwards += readings[i].t_ns < readings[i - 1].t_ns;
  std::stable_sort(readings.begin(), readings.end(),
                   [](const TemperatureReading& a, const TemperatureReading& b) { return a.t_ns < b.t_ns; });
  log.temp_degC.resize(log.size());
  std::size_t k = 0;  // readings[k] is the last reading at or before the sample (when any)
  for (std::size_t i = 0; i < log.size(); ++i) {
    const std::int64_t t = log.t_ns[i];
    while (k + 1 < readings.size() && readings[k + 1].t_ns <= t) ++k;
    const TemperatureReading& a = readings[k];
    if (t <= a.t_ns || k + 1 == readings.size()) {
      log.temp_degC[i] = a.degC;
      continue;
    }
    const TemperatureReading& b = readings[k + 1];
    const double w = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    log.temp_degC[i] = a.degC + w * (b.degC - a.degC);
  }
  const double interval_s =
      readings.size() > 1 ? held_s(readings.front().t_ns, readings.back().t_ns) / double(readings.size() - 1) : 0.0;
  const double before_s = held_s(log.t_ns.front(), readings.front().t_ns);
  const double after_s = held_s(readings.back().t_ns, log.t_ns.back());
  const double limit_s = 2.0 * interval_s;
  std::string order;
  if (backwards > 0)
    order = "temperature topic '" + topic + "': its stamps go backwards " + std::to_string(backwards) +
            " time(s): the readings are matched in time order; ";
  if (readings.size() > 1 && before_s <= limit_s && after_s <= limit_s)
    return order.empty() ? order : order.substr(0, order.size() - 2);
  char text[256];
  std::snprintf(text, sizeof text,
                "temperature topic '%s': %zu reading(s) over the log; %.3g s before the first and %.3g s after the "
                "last take the nearest reading",
                topic.c_str(), readings.size(), std::max(before_s, 0.0), std::max(after_s, 0.0));
  return order + text;
}

}  // namespace inswb::detail
