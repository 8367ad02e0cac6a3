// Timing and per-channel checks of `inspect`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <inswb/devices/rank_select.hpp>

#include "inspect_parts.hpp"

namespace inswb::detail {
namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

template <class Dt>
DtHistogram histogram_of(std::size_t n, const Dt& dt, double lo_dt, double hi_dt, double median) {
  DtHistogram h;
  const double lo = std::max(0.0, lo_dt);
  const double hi = std::min(hi_dt, 3.0 * median);
  const int bins = hi - lo < 1e-9 * median ? 1 : 20;
  const double width = bins == 1 ? std::max(1e-9, 0.02 * median) : (hi - lo) / bins;
  const double start = bins == 1 ? median - 0.5 * width : lo;
  for (int i = 0; i <= bins; ++i) h.edges_s.push_back(start + i * width);
  h.counts.assign(bins, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double d = dt(k);
    const double pos = (d - start) / width;
    if (pos >= bins) {
      if (d <= hi)
        ++h.counts.back();
      else
        ++h.above;
    } else {
      ++h.counts[static_cast<std::size_t>(std::max(0.0, pos))];
    }
  }
  return h;
}

// IMUs sample between about 10 Hz and 10 kHz. A time column in the wrong unit moves the rate by
// a factor of 1000 (or 10^6, 10^9) out of that band; with a profile the nominal rate decides. A
// unit the file or --time-unit declares is obeyed (DESIGN "Command line and files"): outside the
// band it is only a warning (NIST's NBS14 set and averaged outputs run at 1 Hz), and only a
// profile's rate that it misses by a power of 1000 refutes it.
Finding time_unit_finding(double rate_hz, const InspectOptions& o) {
  constexpr double kLo = 5.0, kHi = 50'000.0;
  const double nominal = o.profile ? o.profile->rate_hz : 0.0;
  const std::string declared = o.time_unit ? time_unit_name(*o.time_unit) : "";
  // A pass reads the same for every format (a CSV inswb wrote declares t[s], a NovAtel log does not).
  const std::string against =
      nominal > 0.0 ? fmt(" (the profile says %.6g Hz)", nominal) : std::string(" (IMUs run at 5 Hz to 50 kHz)");
  const std::string pass_text = fmt("the time column gives %.6g Hz", rate_hz) + against;
  const std::string text = fmt("the time column gives %.6g Hz", rate_hz) +
                           (declared.empty() ? "" : " in its declared unit [" + declared + "]") + against;
  if (!(rate_hz > 0.0)) return {"time_units", Verdict::kPass, pass_text};
  // The time unit read as seconds that explains a rate 1000^k too slow (k > 0) or too fast.
  static const struct {
    int k;
    const char* unit;
    const char* what;
  } kCands[] = {{1, "ms", "milliseconds read as seconds"},
                {2, "us", "microseconds read as seconds"},
                {3, "ns", "nanoseconds read as seconds"},
                {-1, "s", "seconds read as milliseconds"}};
  if (nominal > 0.0) {
    if (std::abs(rate_hz / nominal - 1.0) < 0.2) return {"time_units", Verdict::kPass, pass_text};
    // A log may run slower than its profile's nominal rate (an output rate set lower: the IMU500
    // at 100 Hz of 600), hardly faster: a mix-up is a rate that 1000^k brings to N/10 .. 1.5 N.
    // The demo's 200 Hz accelerometer session in ms under t[s] gives 0.2 Hz for 600 Hz; read as
    // it came, calibrate accel found 4671 "static poses" in it.
    for (const auto& c : kCands) {
      const double scaled = rate_hz * std::pow(1000.0, c.k);
      if (scaled < 0.1 * nominal || scaled > 1.5 * nominal) continue;
      const double factor = nominal / rate_hz;
      const std::string by = factor >= 1.0 ? fmt("%.4g times faster", factor) : fmt("%.4g times slower", 1.0 / factor);
      if (declared.empty())
        return {"time_units", Verdict::kFail,
                text + ": looks like " + c.what + " (name the column t[" + c.unit + "] or give --time-unit " + c.unit +
                    ")"};
      return {
          "time_units", Verdict::kFail,
          text + ": the profile's rate is " + by +
              fmt(", which a factor 10^%.0f explains, not the declared unit: ", 3.0 * std::abs(c.k)) + c.what +
              "? (fix the time unit of the header or --time-unit, or the profile's rate_hz; --force computes anyway)"};
    }
    if (rate_hz >= 0.1 * nominal && rate_hz <= 1.5 * nominal)
      return {"time_units", Verdict::kPass, pass_text + ": no time unit explains the difference (see profile_rate)"};
    return {"time_units", Verdict::kWarn,
            text + ": far from the profile's rate, and no time unit explains it (an averaged or decimated output?)"};
  }
  if (rate_hz >= kLo && rate_hz <= kHi) return {"time_units", Verdict::kPass, pass_text};
  if (!declared.empty())
    return {"time_units", Verdict::kWarn,
            text + ": outside the IMU band, read in the declared unit as given (an averaged or decimated output?)"};
  for (const auto& c : kCands) {
    const double scaled = rate_hz * std::pow(1000.0, c.k);
    if (scaled >= kLo && scaled <= kHi)
      return {
          "time_units", Verdict::kFail,
          text + ": looks like " + c.what + " (name the column t[" + c.unit + "] or give --time-unit " + c.unit + ")"};
  }
  return {
      "time_units", Verdict::kFail,
      text +
          ": implausible for an IMU (wrong time unit or --rate? a header t[s] or --time-unit s declares a slow log)"};
}

}  // namespace

void check_timing(const CheckedLog& log, const std::vector<LogAnomaly>& anomalies, const InspectOptions& o,
                  InspectReport& r) {
  const std::int64_t* t = log.view.t_ns;
  const std::size_t n = log.view.size - 1;  // intervals, computed where they are needed: no copy
  const auto dt = [t](std::size_t k) { return static_cast<double>(t[k + 1] - t[k]) * 1e-9; };
  const double median = median_of(n, dt);
  double sum = 0.0, sum2 = 0.0, lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = dt(k);
    sum += d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double mean = sum / n;
  for (std::size_t k = 0; k < n; ++k) sum2 += (dt(k) - mean) * (dt(k) - mean);
  r.dt = {median, mean, lo, hi, std::sqrt(sum2 / n)};
  // The rate from the mean of the ordinary intervals: the median of integer nanoseconds is off by
  // up to 0.5 ns (0.3 ppm at 600 Hz), the mean of the intervals between gaps is not.
  std::int64_t ordinary_ns = 0;  // whole nanoseconds: the sum is exact
  std::size_t ordinary = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = dt(k);
    if (d > 0.0 && d <= o.gap_factor * median) {
      ordinary_ns += t[k + 1] - t[k];
      ++ordinary;
    }
  }
  r.rate_hz =
      ordinary > 0 && ordinary_ns > 0 ? static_cast<double>(ordinary) * 1e9 / static_cast<double>(ordinary_ns) : 0.0;
  r.duration_s = static_cast<double>(t[n] - t[0]) * 1e-9 + (r.rate_hz > 0.0 ? 1.0 / r.rate_hz : 0.0);
  r.histogram = histogram_of(n, dt, lo, hi, median);
  for (std::size_t k = 0; k < n; ++k) {
    if (dt(k) > o.gap_factor * median) r.gaps.push_back({static_cast<double>(t[k] - t[0]) * 1e-9, dt(k), k + 1});
  }
  log.view.done_with(t, log.view.size * sizeof(std::int64_t));
  long first_time_line = 0, first_nan_line = 0, first_crc_line = 0;
  for (const auto& a : anomalies) {
    if (a.kind == LogAnomaly::Kind::kBadChecksum) {
      ++r.bad_checksum;
      if (!first_crc_line) first_crc_line = a.line;
    } else if (a.kind == LogAnomaly::Kind::kNonFinite) {
      ++r.non_finite;
      if (!first_nan_line) first_nan_line = a.line;
    } else {
      ++(a.kind == LogAnomaly::Kind::kTimeDuplicated ? r.time_duplicated : r.time_not_increasing);
      if (!first_time_line) first_time_line = a.line;
    }
  }
  if (!(median > 0.0)) {
    r.findings.push_back({"time", Verdict::kFail, "the median time step is not positive: time does not advance"});
  } else if (r.time_not_increasing + r.time_duplicated > 0) {
    r.findings.push_back({"time", Verdict::kFail,
                          fmt("%.0f samples go backwards in time and %.0f repeat a timestamp (first at line %.0f)",
                              double(r.time_not_increasing), double(r.time_duplicated), double(first_time_line))});
  } else {
    r.findings.push_back(
        {"time", Verdict::kPass,
         fmt("strictly increasing; rate %.6g Hz, dt jitter (std) %.3g us", r.rate_hz, r.dt.std_s * 1e6)});
  }
  if (r.gaps.empty()) {
    r.findings.push_back(
        {"gaps", Verdict::kPass,
         fmt("no gaps (largest dt %.4g ms, %.3g x the median)", r.dt.max_s * 1e3, r.dt.max_s / median)});
  } else {
    double missing = 0.0;
    for (const auto& g : r.gaps) missing += g.length_s / median - 1.0;
    const auto& worst = *std::max_element(r.gaps.begin(), r.gaps.end(),
                                          [](const Gap& a, const Gap& b) { return a.length_s < b.length_s; });
    r.findings.push_back({"gaps", Verdict::kWarn,
                          fmt("%.0f gaps, about %.0f samples missing; the longest lasts %.4g s", double(r.gaps.size()),
                              missing, worst.length_s) +
                              fmt(" at t = %.3f s", worst.t_s)});
  }
  if (r.non_finite > 0) {
    r.findings.push_back(
        {"non_finite", Verdict::kFail,
         fmt("%.0f NaN or infinite values (first at line %.0f)", double(r.non_finite), double(first_nan_line))});
  } else {
    r.findings.push_back({"non_finite", Verdict::kPass, "no NaN or infinite values"});
  }
  if (r.bad_checksum > 0)
    r.findings.push_back({"checksum", Verdict::kFail,
                          fmt("%.0f records fail their CRC and were left out (first at record %.0f)",
                              double(r.bad_checksum), double(first_crc_line))});
  r.device_flagged = log.device_flagged;
  if (r.device_flagged > 0)
    r.findings.push_back({"device_status", Verdict::kWarn,
                          fmt("the device flagged %.0f samples as in error (IMU status word kept in the log)",
                              double(r.device_flagged))});
  r.findings.push_back(time_unit_finding(r.rate_hz, o));
  if (o.profile && o.profile->rate_hz > 0.0 && std::abs(r.rate_hz / o.profile->rate_hz - 1.0) > 0.01) {
    r.findings.push_back({"profile_rate", Verdict::kWarn,
                          fmt("the profile says %.6g Hz but the log runs at %.6g Hz", o.profile->rate_hz, r.rate_hz)});
  }
}

void check_channels(const CheckedLog& log, const InspectOptions& o, double median_dt, InspectReport& r) {
  std::size_t saturated_total = 0;
  std::string saturated_names, flat_names;
  const double flat_limit_s = std::max(2.0, 200.0 * median_dt);
  for (int c = 0; c < kChannelCount; ++c) {
    const double* v = log.view.channel[c];
    if (!v) continue;
    const std::size_t size = log.view.size;
    ChannelSummary s;
    s.channel = static_cast<Channel>(c);
    double sum = 0.0, sum2 = 0.0, lo = INFINITY, hi = -INFINITY;
    std::size_t n = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const double x = v[k];
      if (!std::isfinite(x)) continue;
      sum += x;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      ++n;
    }
    if (n == 0) {
      log.view.done_with(v, size * sizeof(double));
      continue;
    }
    s.mean = sum / n;
    for (std::size_t k = 0; k < size; ++k)
      if (std::isfinite(v[k])) sum2 += (v[k] - s.mean) * (v[k] - s.mean);
    s.std = std::sqrt(sum2 / n);
    s.min = lo;
    s.max = hi;
    // Saturation: at the profile's full scale, or (no range known) runs of ≥ 3 at an extreme.
    const bool gyro = c < 3;
    const Signal sig = gyro ? log.view.gyro_signal : log.view.accel_signal;
    const double range = o.profile ? (gyro ? o.profile->gyro.range : o.profile->accel.range) : 0.0;
    std::size_t run = 1, longest = 1;
    for (std::size_t k = 0; k < size; ++k) {
      if (k > 0 && v[k] == v[k - 1]) {
        longest = std::max(longest, ++run);
      } else {
        run = 1;
      }
      const double si = sig == Signal::kIncrement ? v[k] / median_dt : v[k];
      const bool at_range = range > 0.0 && sig != Signal::kCounts && std::abs(si) >= 0.999 * range;
      const bool clipped =
          range == 0.0 && hi > lo && (v[k] == hi || v[k] == lo) && k >= 2 && v[k - 1] == v[k] && v[k - 2] == v[k];
      s.saturated += at_range || clipped;
    }
    log.view.done_with(v, size * sizeof(double));  // a mapped log keeps none of it resident
    s.longest_flat_s = static_cast<double>(longest) * median_dt;
    if (s.saturated > 0)
      saturated_names += std::string(saturated_names.empty() ? "" : ", ") + channel_name(s.channel) + " (" +
                         std::to_string(s.saturated) + ")";
    if (s.longest_flat_s >= flat_limit_s)
      flat_names +=
          std::string(flat_names.empty() ? "" : ", ") + channel_name(s.channel) + fmt(" (%.3g s)", s.longest_flat_s);
    saturated_total += s.saturated;
    r.channels.push_back(s);
  }
  r.findings.push_back(saturated_total == 0
                           ? Finding{"saturation", Verdict::kPass, "no samples at full scale or clipped"}
                           : Finding{"saturation", Verdict::kWarn, "saturated or clipped samples: " + saturated_names});
  r.findings.push_back(
      flat_names.empty()
          ? Finding{"flat_line", Verdict::kPass, fmt("no channel repeats one value for %.3g s or longer", flat_limit_s)}
          : Finding{"flat_line", Verdict::kWarn,
                    "a channel repeats one value for a long time (stuck "
                    "sensor, or a very coarse quantization): " +
                        flat_names});
}

}  // namespace inswb::detail
