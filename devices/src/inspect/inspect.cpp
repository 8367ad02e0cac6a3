#include <algorithm>
#include <inswb/devices/inspect.hpp>
#include <stdexcept>

#include "inspect_parts.hpp"

namespace inswb {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kPass:
      return "PASS";
    case Verdict::kWarn:
      return "WARN";
    case Verdict::kFail:
      return "FAIL";
    case Verdict::kSkipped:
      return "SKIP";
  }
  return "?";
}

bool InspectReport::has_failures() const {
  return std::any_of(findings.begin(), findings.end(), [](const Finding& f) { return f.verdict == Verdict::kFail; });
}

namespace detail {

void CheckedLog::done_with(std::size_t begin, std::size_t end) const {
  if (end <= begin) return;
  view.done_with(view.t_ns + begin, (end - begin) * sizeof(std::int64_t));
  for (const double* c : view.channel)
    if (c) view.done_with(c + begin, (end - begin) * sizeof(double));
}

}  // namespace detail

namespace {

// The options with the log's declared time unit, unless the caller gave one.
InspectOptions with_time_unit(const ImuLog& log, const InspectOptions& options) {
  InspectOptions o = options;
  if (!o.time_unit) o.time_unit = log.time_unit;
  return o;
}

}  // namespace

InspectReport inspect(const ImuLog& log, const std::vector<LogAnomaly>& anomalies, const InspectOptions& options) {
  return inspect(view_of(log), log.site, log.device_flagged(), anomalies, with_time_unit(log, options));
}

InspectReport inspect(const LogView& view, const std::optional<Geodetic>& log_site, std::size_t device_flagged,
                      const std::vector<LogAnomaly>& anomalies, const InspectOptions& options) {
  if (view.size < 2) throw std::invalid_argument("inspect: the log needs at least two samples");
  const detail::CheckedLog log{view, log_site, device_flagged};
  InspectReport r;
  r.n_samples = view.size;
  detail::check_timing(log, anomalies, options, r);
  if (!(r.dt.median_s > 0.0)) return r;
  detail::check_channels(log, options, r.dt.median_s, r);
  detail::check_rest(log, options, r.dt.median_s, r);
  return r;
}

InspectReport inspect_motion(const LogView& view, const InspectOptions& options) {
  if (view.size < 2) throw std::invalid_argument("inspect_motion: the log needs at least two samples");
  InspectReport r;
  r.n_samples = view.size;
  r.dt.median_s = median_dt_s(view.t_ns, view.size);
  if (r.dt.median_s > 0.0) detail::check_rest(detail::CheckedLog{view, std::nullopt, 0}, options, r.dt.median_s, r);
  return r;
}

std::vector<Finding> unit_check_failures(const ImuLog& log, const InspectOptions& options, std::size_t max_samples) {
  return unit_check_failures(view_of(log), log.site, with_time_unit(log, options), max_samples);
}

std::vector<Finding> unit_check_failures(const LogView& view, const std::optional<Geodetic>& log_site,
                                         const InspectOptions& options, std::size_t max_samples) {
  std::vector<Finding> out = unit_check_findings(view, log_site, options, max_samples);
  out.erase(std::remove_if(out.begin(), out.end(), [](const Finding& f) { return f.verdict != Verdict::kFail; }),
            out.end());
  return out;
}

std::vector<Finding> unit_check_findings(const ImuLog& log, const InspectOptions& options, std::size_t max_samples) {
  return unit_check_findings(view_of(log), log.site, with_time_unit(log, options), max_samples);
}

std::vector<Finding> unit_check_findings(const LogView& view, const std::optional<Geodetic>& log_site,
                                         const InspectOptions& options, std::size_t max_samples) {
  if (view.size < 2) return {};
  detail::CheckedLog head{view, log_site, 0};
  head.view.size = std::min(view.size, max_samples);  // the first samples, read where they are
  InspectReport r;
  r.n_samples = view.size;
  detail::check_timing(head, {}, options, r);
  if (r.dt.median_s > 0.0) detail::check_rest(head, options, r.dt.median_s, r);
  std::vector<Finding> out, warnings;
  for (const Finding& f : r.findings) {
    const bool unit_check = f.check == "time_units" || f.check == "accel_units" || f.check == "gyro_units";
    if (unit_check && f.verdict == Verdict::kFail) out.push_back(f);
    if (f.check == "time_units" && f.verdict == Verdict::kWarn) warnings.push_back(f);
  }
  out.insert(out.end(), warnings.begin(), warnings.end());
  return out;
}

Validation validate(const InspectOptions& o) {
  if (auto p = check_range("window_s", o.window_s, 0.0, 3600.0)) return p;
  if (auto p = check_range("gap_factor", o.gap_factor, 1.0, 1e6)) return p;
  return check_range("motion_factor", o.motion_factor, 1.0, 1e6);
}

}  // namespace inswb
