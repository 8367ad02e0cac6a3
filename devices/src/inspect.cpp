#include <inswb/devices/inspect.hpp>

#include <algorithm>
#include <stdexcept>

#include "inspect_parts.hpp"

namespace inswb {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kWarn: return "WARN";
    case Verdict::kFail: return "FAIL";
    case Verdict::kSkipped: return "SKIP";
  }
  return "?";
}

bool InspectReport::has_failures() const {
  return std::any_of(findings.begin(), findings.end(), [](const Finding& f) { return f.verdict == Verdict::kFail; });
}

InspectReport inspect(const ImuLog& log, const std::vector<LogAnomaly>& anomalies, const InspectOptions& options) {
  if (log.size() < 2) throw std::invalid_argument("inspect: the log needs at least two samples");
  InspectReport r;
  r.n_samples = log.size();
  detail::check_timing(log, anomalies, options, r);
  if (!(r.dt.median_s > 0.0)) return r;
  detail::check_channels(log, options, r.dt.median_s, r);
  detail::check_rest(log, options, r.dt.median_s, r);
  return r;
}

}  // namespace inswb
