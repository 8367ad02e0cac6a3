#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/align/feasibility.hpp>
#include <inswb/align/pipeline.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/parallel.hpp>
#include <stdexcept>
#include <string>

namespace inswb::align {
namespace {

struct LowPass {
  double cutoff_hz = 0.0;
  std::size_t taps = 0;
  std::string note;
};

// The filter of the options at the log's rate (pipeline.hpp AlignmentOptions).
LowPass lowpass_for(const AlignmentOptions& o, double rate_hz, const std::string& source) {
  LowPass lp;
  constexpr double kDefaultCutoffHz = 5.0, kNyquistFraction = 0.4;
  lp.cutoff_hz = o.cutoff_hz.value_or(kDefaultCutoffHz);
  if (!o.cutoff_hz && !(lp.cutoff_hz < 0.5 * rate_hz)) {
    lp.cutoff_hz = kNyquistFraction * 0.5 * rate_hz;
    char b[160];
    std::snprintf(b, sizeof b,
                  "cutoff %.4g Hz: 0.4 x the Nyquist rate of this %.4g Hz log (the default 5 Hz lies above it)",
                  lp.cutoff_hz, rate_hz);
    lp.note = b;
  }
  if (!(lp.cutoff_hz < 0.5 * rate_hz))
    throw InputError(source, 0, 0,
                     "the low-pass cutoff (" + std::to_string(lp.cutoff_hz) +
                         " Hz) must lie below half the log's rate (" + std::to_string(rate_hz) +
                         " Hz): give a lower --cutoff, or 0 for none");
  constexpr double kTapsSeconds = 1.0;
  constexpr std::size_t kMinTaps = 31, kMaxTaps = 100001;
  const auto one_second = static_cast<std::size_t>(std::llround(kTapsSeconds * rate_hz)) | 1u;
  lp.taps = o.taps.value_or(std::clamp(one_second, kMinTaps, kMaxTaps));
  return lp;
}

// Filters, then drops the (taps − 1)/2 samples at each end, whose output leans on the reflected
// signal: the reflection has a kink for any signal with a slope (vibration), and its low-passed
// transient moved a cumulative-mean heading by 1.7° under 25 Hz engine vibration. Returns how many
// samples were dropped at the start.
std::size_t lowpass(ImuLog& log, const LowPass& lp, Window window) {
  const double rate = 1.0 / median_dt_s(log);
  std::size_t taps = std::min(lp.taps, log.size() % 2 == 1 ? log.size() : log.size() - 1);
  if (taps % 2 == 0) --taps;
  const std::vector<double> h = sinc_lowpass(lp.cutoff_hz, rate, taps, window);
  parallel_for(kChannelCount, hardware_threads(), [&](std::size_t c, int) { filter_zero_phase(log.channel[c], h); });
  const std::size_t half = taps / 2;
  if (log.size() <= 4 * half + 3) return 0;  // too short to spare the edges: keep them
  const auto trim = [half](auto& v) {
    v.erase(v.end() - static_cast<std::ptrdiff_t>(half), v.end());
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(half));
  };
  trim(log.t_ns);
  for (auto& y : log.channel) trim(y);
  return half;
}

// The disturbance is judged on spike-free data (a single 2 rad/s spike moves a 1 s mean far
// beyond the noise), cleaned by the running-median rule, which keeps real motion. One channel at
// a time, read through the cleaning instead of a cleaned copy of the log.
DisturbanceReport probe_disturbance(const ImuLog& log, const AlignmentOptions& o, const OutlierOptions& local,
                                    const DisturbanceOptions& d) {
  const auto per_second = static_cast<std::size_t>(std::llround(1.0 / median_dt_s(log)));
  std::array<std::vector<double>, kChannelCount> means;
  std::vector<double> scratch;
  for (int c = 0; c < kChannelCount; ++c) {
    const std::vector<double>& y = log.channel[c];
    const std::vector<bool> bad =
        o.remove_outliers ? outlier_flags(y, local, scratch) : std::vector<bool>(y.size(), false);
    CleanedReader cleaned(y, bad);
    means[c] = second_means(y.size(), per_second, cleaned);
  }
  return judge_disturbance(means, d);
}

// Every `step`-th sample of the log as it was given (`n_original` samples); a log that has since
// lost `shift` samples at the start (and as many at the end) gives NaN there.
void trace_into(const ImuLog& log, std::size_t step, std::size_t n_original, std::size_t shift,
                std::array<std::vector<double>, kChannelCount>& out) {
  for (int c = 0; c < kChannelCount; ++c)
    for (std::size_t k = 0; k < n_original; k += step)
      out[c].push_back(k >= shift && k - shift < log.size() ? log.channel[c][k - shift] : std::nan(""));
}

std::size_t first_after(const ImuLog& log, double t_rel_s) {
  const auto t_end = log.t_ns.front() + static_cast<std::int64_t>(std::llround(t_rel_s * 1e9));
  return static_cast<std::size_t>(std::upper_bound(log.t_ns.begin(), log.t_ns.end(), t_end) - log.t_ns.begin());
}

void truncate(ImuLog& log, std::size_t n) {
  log.t_ns.resize(n);
  for (auto& y : log.channel) y.resize(n);
}

// The mean rate of the whole log (rates, body axes).
Eigen::Vector3d mean_rate(const ImuLog& log) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    double sum = 0.0;
    for (double v : log.channel[a]) sum += v;
    mean[a] = sum / static_cast<double>(log.channel[a].size());
  }
  return mean;
}

// The gyro bias the inertial-frame fit would integrate: the prior, or the mean rate less the Earth
// rate where the mean lies beyond Ω + 6σ of the prior (an uncalibrated MEMS given a tactical
// prior), as gyro_bias_from_means judges it once a coarse attitude exists.
double integrated_bias(const ImuLog& log, const FineModel& model, const SiteReference& site) {
  const double mean = mean_rate(log).norm(), earth = site.omega_ie_n.norm();
  const bool violated =
      mean > earth + kConsistencySigmas * std::sqrt(3.0) * std::hypot(model.gyro.bias_sigma, earth_rate_rad_s());
  return violated ? mean - earth : model.gyro.bias_sigma;
}

}  // namespace

const char* method_name(CoarseMethod m) {
  switch (m) {
    case CoarseMethod::kAuto:
      return "auto";
    case CoarseMethod::kAnalytic:
      return "analytic";
    case CoarseMethod::kInertial:
      return "inertial";
  }
  return "?";
}

AlignmentResult align_static(ImuLog log, const SiteReference& site, const FineModel& model, const AlignmentOptions& o) {
  if (!log.has_gyro() || !log.has_accel()) throw std::invalid_argument("alignment needs both triads");
  if (log.size() < 3) throw InsufficientDataError("alignment needs more than two samples");
  log = to_rates(std::move(log));
  AlignmentResult r;
  const std::size_t step =
      std::max<std::size_t>(1, (log.size() + o.trace_points - 1) / std::max<std::size_t>(1, o.trace_points));
  for (std::size_t k = 0; k < log.size(); k += step)
    r.trace.t_s.push_back(static_cast<double>(log.t_ns[k] - log.t_ns.front()) * 1e-9);
  trace_into(log, step, log.size(), 0, r.trace.raw);
  const double raw_duration = static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9;
  OutlierOptions local = o.outliers;
  local.local_window = local.local_window > 0 ? local.local_window : 11;
  DisturbanceOptions dopt{model.gyro.white, model.accel.white, o.disturbance_factor};
  if ((dopt.gyro_arw > 0.0 || dopt.accel_vrw > 0.0) && raw_duration >= 10.0)
    r.disturbance = probe_disturbance(log, o, local, dopt);
  const bool disturbed = r.disturbance && r.disturbance->disturbed;
  r.outlier_rule =
      o.outlier_rule == OutlierRule::kAuto ? (disturbed ? OutlierRule::kNone : OutlierRule::kGlobal) : o.outlier_rule;
  if (!o.remove_outliers) r.outlier_rule = OutlierRule::kNone;
  if (r.outlier_rule != OutlierRule::kNone) {  // paper §2.3
    OutlierOptions chosen = o.outliers;
    chosen.local_window = r.outlier_rule == OutlierRule::kLocal ? local.local_window : 0;
    r.outliers = remove_outliers(log, chosen);
  }
  trace_into(log, step, log.size(), 0, r.trace.cleaned);
  const std::size_t n_original = log.size();
  const std::int64_t t_origin_ns = log.t_ns.front();
  const LowPass lp = lowpass_for(o, 1.0 / median_dt_s(log), log.source);
  r.cutoff_hz = lp.cutoff_hz;
  r.taps = lp.cutoff_hz > 0.0 ? lp.taps : 0;
  r.filter_note = lp.note;
  const std::size_t shift = lp.cutoff_hz > 0.0 ? lowpass(log, lp, o.window) : 0;
  trace_into(log, step, n_original, shift, r.trace.lowpassed);
  const double duration = static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9;

  // The inertial-frame method integrates the gyros over its window: a bias b turns its attitude by
  // b × T (a real MPU-9150's 3 deg/s over 19 s: 57°). Where b × T exceeds kMaxLevelWanderRad the
  // base is levelled from the mean of f instead, which holds on sway only: a base whose f turns by
  // more than kMaxLevelWanderRad is then not one attitude, and is refused.
  const double inertial_T = o.coarse.fixed_duration_s > 0.0 ? o.coarse.fixed_duration_s
                            : o.inertial_duration_s > 0.0   ? o.inertial_duration_s
                                                            : 0.9 * duration;
  const bool inertial_holds = integrated_bias(log, model, site) * inertial_T <= kMaxLevelWanderRad;
  const bool gyros_find_north = predict(model, site, {raw_duration}).heading_observable && inertial_holds;
  if (disturbed && !inertial_holds && o.method == CoarseMethod::kAuto &&
      r.disturbance->tilt_wander_rad > kMaxLevelWanderRad) {
    char b[400];
    std::snprintf(
        b, sizeof b,
        "the base is not static: its specific force turns by up to %.3g deg (1 s means, at %.0f s), and gyros of this "
        "bias cannot follow the motion; record the unit at rest (or cut the rest with --start/--end)",
        r.disturbance->tilt_wander_rad * 57.29577951308232, r.disturbance->tilt_wander_at_s);
    throw InputError(log.source, 0, 0, b);
  }
  r.method = o.method == CoarseMethod::kAuto
                 ? (disturbed && inertial_holds ? CoarseMethod::kInertial : CoarseMethod::kAnalytic)
                 : o.method;

  CoarseOptions co = o.coarse;
  co.down_n = site.g_n.normalized();
  r.coarse = run_coarse(log, co);
  if (o.coarse.fixed_duration_s > 0.0 &&
      r.coarse.stop_time_s + 2.0 / o.coarse.output_rate_hz < o.coarse.fixed_duration_s)
    throw InsufficientDataError("the log is shorter than the fixed coarse duration");
  if (r.method == CoarseMethod::kAnalytic) {
    r.coarse_used = r.coarse.solution;
    r.coarse_end_s = r.coarse.stop_time_s;
    if (!r.coarse.stopped_by_rule && o.coarse.fixed_duration_s <= 0.0) {
      // The rule watches the heading; where the gyros cannot find north there is none to wait for,
      // and a short rest still levels (a 7 s rest of a hand-held MPU-9150).
      if (duration < 2.0 * o.coarse.window_s && gyros_find_north)
        throw InsufficientDataError("the log is shorter than two windows of the coarse stop rule (" +
                                    std::to_string(std::lround(2.0 * o.coarse.window_s)) +
                                    " s): record longer or give a fixed coarse duration");
      // The rule never fired: the coarse stage hands over at half the log, so that the EKF has
      // the other half (the result says stopped_by_rule: false).
      const auto it = std::lower_bound(r.coarse.history.begin(), r.coarse.history.end(), 0.5 * duration,
                                       [](const CoarseSample& s, double t) { return s.t_s < t; });
      const CoarseSample& at = it == r.coarse.history.end() ? r.coarse.history.back() : *it;
      r.coarse_used.C_b_n = C_b_n_from_euler(at.euler_nb);
      r.coarse_used.euler_nb = at.euler_nb;
      r.coarse_end_s = at.t_s;
    }
  } else {
    r.coarse_end_s = std::min(inertial_T, duration - 20.0 / o.fine.update_rate_hz);
    r.inertial = inertial_coarse_align(log, first_after(log, r.coarse_end_s), site);
    r.coarse_used.C_b_n = r.inertial->C_b_n;
    r.coarse_used.euler_nb = r.inertial->euler_nb;
  }

  const std::size_t first = first_after(log, r.coarse_end_s);
  if (duration - r.coarse_end_s < 10.0 / o.fine.update_rate_hz)
    throw InsufficientDataError("less than ten filter updates are left after the coarse stage: record a longer log");
  FineStart start;
  start.C_b_n = r.coarse_used.C_b_n;
  start.coarse_duration_s = r.coarse_end_s;
  for (std::size_t k = 0; k < first; ++k) {
    const ImuSample s = log.sample(k);
    start.mean_f_ib_b += s.accel / static_cast<double>(first);
    start.mean_omega_ib_b += s.gyro / static_cast<double>(first);
  }
  FineOptions fo = o.fine;
  if (disturbed) {
    // Sway is real motion, not sensor noise: it loosens the zero-velocity and east-rate
    // measurements and the coarse prior, but does not correlate with the propagation noise.
    const DisturbanceReport& d = *r.disturbance;
    if (r.method == CoarseMethod::kAnalytic) {
      start.noise_inflation = std::max({1.0, d.gyro_ratio, d.accel_ratio});
      start.level_wander_rad = d.tilt_wander_rad;  // a vehicle settling by 0.2° is no 0.02° level
    }
    fo.eceru_extra_white = std::max(fo.eceru_extra_white, d.gyro_ratio * model.gyro.white);
    fo.zupt_sigma_mps = std::max(fo.zupt_sigma_mps, d.accel_ratio * model.accel.white);
  }
  if (o.fine_duration_s > 0.0) truncate(log, std::max(first + 2, first_after(log, r.coarse_end_s + o.fine_duration_s)));
  // Where the data know the gyro bias better than the prior (an uncalibrated MEMS: |ω̄| far
  // beyond Ω), the EKF starts from them instead of from 0 under a prior the data violate.
  r.model_used = model;
  r.gyro_bias_start = gyro_bias_from_means(start, site, model.gyro);
  if (r.gyro_bias_start.used) {
    start.gyro_bias = r.gyro_bias_start.bias;
    // The regressors of the scale factors and the linearization frame take the true rate, not the
    // bias: ω̄ − b̂ (a 2 °/s bias as a regressor lent a 1000 ppm scale factor a 7 °/h lever it does not have).
    start.mean_omega_ib_b -= r.gyro_bias_start.bias;
    r.model_used.gyro.bias_sigma = r.gyro_bias_start.sigma;
  }
  // A heading the gyros cannot find (feasibility.hpp) leaves the EKF the levelling alone.
  fo.level_only = fo.level_only || !predict(r.model_used, site, {duration}).heading_observable;
  if (fo.level_only) {
    // The heading is unknown, so the Earth rate is compensated about an unknown horizontal axis: a
    // horizontal rate error of up to 2 Ω cos L, Ω cos L per axis over a uniform heading, which the
    // bias prior must cover (at 89.5° N an IMU500's 0.02 deg/h prior was "moved" 17σ by 0.26 deg/h).
    const double horizontal = earth_rate_rad_s() * std::cos(site.position.lat_rad);
    r.model_used.gyro.bias_sigma = std::hypot(r.model_used.gyro.bias_sigma, horizontal);
  }
  r.fine = run_fine(log, first, site, start, r.model_used, fo);
  // Every time in the result counts from the first sample of the log as given.
  const double offset = static_cast<double>(log.t_ns.front() - t_origin_ns) * 1e-9;
  for (auto& h : r.coarse.history) h.t_s += offset;
  for (auto& h : r.fine.history) h.t_s += offset;
  r.coarse.stop_time_s += offset;
  r.coarse_end_s += offset;
  return r;
}

}  // namespace inswb::align
