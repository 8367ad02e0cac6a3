#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <inswb/calib/characterize.hpp>
#include <inswb/calib/confidence.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/parallel.hpp>
#include <inswb/devices/units.hpp>
#include <mutex>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace inswb::calib {
namespace {

std::vector<Stretch> contiguous_stretches(const LogView& log, double median_dt, double gap_factor) {
  std::vector<Stretch> s;
  std::size_t begin = 0;
  const auto limit = static_cast<std::int64_t>(gap_factor * median_dt * 1e9);
  for (std::size_t k = 1; k < log.size; ++k) {
    if (log.t_ns[k] - log.t_ns[k - 1] > limit) {
      s.push_back({begin, k});
      begin = k;
    }
  }
  s.push_back({begin, log.size});
  return s;
}

// The moving stretches of `inspect`'s static/moving test, as sample ranges [begin, end) of the log.
// The test's windows start at sample 0 and are whole samples wide, so its stretch times are
// sample times: each maps back to its sample exactly (integer nanoseconds from the first one).
std::vector<Stretch> moving_samples(const LogView& log, MotionCheck& m) {
  std::vector<Stretch> out;
  if (!log.has(Channel::kGx) && !log.has(Channel::kGy) && !log.has(Channel::kGz) && !log.has(Channel::kAx) &&
      !log.has(Channel::kAy) && !log.has(Channel::kAz))
    return out;
  const InspectReport r = inspect_motion(log, InspectOptions{});  // the test and defaults of `inswb inspect`
  if (r.stretches.empty()) return out;
  m.checked = true;
  m.static_fraction = r.static_fraction;
  const double dt = median_dt_s(log.t_ns, log.size);  // inspect's window, in samples
  const auto width = static_cast<std::size_t>(std::max(10.0, std::round(InspectOptions{}.window_s / dt)));
  const auto index_of = [&](double t_s) {
    const std::int64_t t = log.t_ns[0] + std::llround(t_s * 1e9);
    return static_cast<std::size_t>(std::lower_bound(log.t_ns, log.t_ns + log.size, t) - log.t_ns);
  };
  for (std::size_t i = 0; i < r.stretches.size(); ++i) {
    const auto& s = r.stretches[i];
    if (!s.moving) continue;
    ++m.moving_stretches;
    m.moving.push_back({s.t_begin_s, s.t_end_s});
    // One window more on either side: the test cannot place motion inside a window, and the tail
    // of a turn's ramp at a window's edge (3 deg/s for 20 ms at 250 Hz) stays below its threshold
    // while it multiplies the short-tau deviations (measured: 15x in sigma^2 at m = 4 in one rest
    // stretch). The samples after the last whole window belong to it.
    const std::size_t begin = index_of(s.t_begin_s), end = i + 1 == r.stretches.size() ? log.size : index_of(s.t_end_s);
    out.push_back({begin > width ? begin - width : 0, std::min(log.size, end + width)});
  }
  return out;
}

// The gap stretches minus the moving ones.
std::vector<Stretch> rest_of(const std::vector<Stretch>& stretches, const std::vector<Stretch>& moving) {
  std::vector<Stretch> out;
  for (const Stretch& s : stretches) {
    std::size_t begin = s.begin;
    for (const Stretch& m : moving) {
      if (m.end <= begin || m.begin >= s.end) continue;
      if (m.begin > begin) out.push_back({begin, m.begin});
      begin = std::max(begin, m.end);
    }
    if (begin < s.end) out.push_back({begin, s.end});
  }
  return out;
}

// What the Allan analysis needs of the rest: two decades of τ above the sample interval (τ0 …
// 100 τ0, over which white noise's −½ slope is told from quantization's −1 and the flicker
// floor), with an EDF of 10 at 100 τ0 (±22 % in σ): stretches of 201 samples or more, about 800
// samples in all. The EDF is white FM's, for the statistic asked.
constexpr std::size_t kNeededFactor = 100;
constexpr double kNeededEdf = 10.0;
double rest_edf(const std::vector<Stretch>& rest, Statistic s) {
  double edf = 0.0;
  for (const Stretch& r : rest) {
    const std::size_t n_phase = r.end - r.begin + 1;
    if (n_phase > static_cast<std::size_t>(difference_order(s)) * kNeededFactor)
      edf += edf_of(s, 0, kNeededFactor, n_phase);
  }
  return edf;
}

double median_interval_s(const LogView& log) {
  // The median of a strided sample of intervals: exact for uniform logs, cheap for 52 M samples.
  std::vector<std::int64_t> dt;
  const std::size_t step = std::max<std::size_t>(1, log.size / 100000);
  for (std::size_t k = 1; k < log.size; k += step) dt.push_back(log.t_ns[k] - log.t_ns[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return static_cast<double>(dt[dt.size() / 2]) * 1e-9;
}

// The warm-up blocks: 10 s, or a hundredth of the log when longer; 0 when too few for a verdict.
std::size_t warmup_block(std::size_t n, double dt) {
  const std::size_t block = std::max<std::size_t>(static_cast<std::size_t>(10.0 / dt), n / 100);
  return block == 0 || n / block < 20 ? 0 : block;
}

// A warm-up transient: the first blocks' means stand out from the rest by far more than the
// blocks scatter among themselves, and the excess decays. The verdict depends on the means only
// up to a common offset and scale.
std::optional<double> warmup_from_means(const std::vector<double>& means, std::size_t block, double dt) {
  std::vector<double> later(means.begin() + static_cast<std::ptrdiff_t>(means.size() / 2), means.end());
  std::nth_element(later.begin(), later.begin() + static_cast<std::ptrdiff_t>(later.size() / 2), later.end());
  const double centre = later[later.size() / 2];
  std::vector<double> dev;
  for (std::size_t i = means.size() / 2; i < means.size(); ++i) dev.push_back(std::abs(means[i] - centre));
  std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2), dev.end());
  const double spread = 1.4826 * dev[dev.size() / 2];  // MAD -> σ
  if (!(spread > 0.0) || std::abs(means[0] - centre) < 6.0 * spread) return std::nullopt;
  std::size_t i = 0;
  while (i < means.size() && std::abs(means[i] - centre) > 3.0 * spread) ++i;
  return static_cast<double>(i * block) * dt;
}

std::optional<double> warmup_end(const double* y, std::size_t n, double dt) {
  const std::size_t block = warmup_block(n, dt);
  if (block == 0) return std::nullopt;
  std::vector<double> means;
  for (std::size_t b = 0; b + block <= n; b += block) {
    double s[8] = {};  // eight partial sums: a vector loop instead of one chain of dependent adds
    std::size_t k = b;
    for (; k + 8 <= b + block; k += 8)
      for (std::size_t l = 0; l < 8; ++l) s[l] += y[k + l];
    for (; k < b + block; ++k) s[0] += y[k];
    means.push_back((((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) / static_cast<double>(block));
  }
  return warmup_from_means(means, block, dt);
}

// The same from the phase of the whole axis (x_0 = 0, x_{k+1} − x_k = (y_k − ȳ)·scale): a block's
// sum is the difference of two phase values, so no pass over the rates is needed; the offset ȳ
// and the scale do not change the verdict.
std::optional<double> warmup_end_from_phase(const std::vector<double>& x, double dt) {
  const std::size_t n = x.size() - 1, block = warmup_block(n, dt);
  if (block == 0) return std::nullopt;
  std::vector<double> means;
  for (std::size_t b = 0; b + block <= n; b += block) means.push_back(x[b + block] - x[b]);
  return warmup_from_means(means, block, dt);
}

// A spectral line far above the local noise floor: an averaged periodogram of up to 64 segments
// of 1024 samples spread over the log (Welch, Hann window). Periodic motion and vibration show as
// such a line; warm-up and drift do not.
std::optional<double> spectral_line(const double* y, std::size_t n, double dt) {
  constexpr std::size_t kSeg = 1024;
  if (n < 4 * kSeg) return std::nullopt;
  const std::size_t segments = std::min<std::size_t>(64, n / kSeg);
  const std::size_t stride = (n - kSeg) / std::max<std::size_t>(1, segments - 1);
  Eigen::FFT<double> fft;
  std::vector<double> power(kSeg / 2 + 1, 0.0), seg(kSeg);
  std::vector<std::complex<double>> spec;
  for (std::size_t s = 0; s < segments; ++s) {
    const double* x = y + s * stride;
    double mean = 0.0;
    for (std::size_t k = 0; k < kSeg; ++k) mean += x[k];
    mean /= kSeg;
    for (std::size_t k = 0; k < kSeg; ++k)
      seg[k] = (x[k] - mean) * (0.5 - 0.5 * std::cos(2.0 * units::kPi * static_cast<double>(k) / kSeg));
    fft.fwd(spec, seg);
    for (std::size_t f = 0; f < power.size(); ++f) power[f] += std::norm(spec[f]);
  }
  double best = 0.0;
  std::size_t best_f = 0;
  for (std::size_t f = 4; f + 1 < power.size(); ++f) {  // above the lowest bins, which drift fills
    std::vector<double> around;
    for (std::size_t g = f > 20 ? f - 20 : 2; g < std::min(power.size(), f + 21); ++g)
      if (g + 2 < f || g > f + 2) around.push_back(power[g]);
    std::nth_element(around.begin(), around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2), around.end());
    const double floor = around[around.size() / 2];
    // Averaged over ≥ 4 segments, a noise bin exceeds 30× its median with negligible probability.
    if (floor > 0.0 && power[f] > 30.0 * floor && power[f] / floor > best) {
      best = power[f] / floor;
      best_f = f;
    }
  }
  if (best_f == 0) return std::nullopt;
  return static_cast<double>(best_f) / (kSeg * dt);
}

bool constant_channel(const double* y, std::size_t n) {
  for (std::size_t k = 1; k < n; ++k)
    if (y[k] != y[0]) return false;
  return true;
}

// A zero deviation has no logarithm and no χ² interval: such points say "no change", not noise.
void drop_zero_deviations(std::vector<AllanPoint>& pts) {
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [](const AllanPoint& p) { return !(p.dev > 0.0) || !std::isfinite(p.dev); }),
            pts.end());
}

// The noise type at every factor, the factors shared out over the threads (each with its own
// scratch buffer): strided reads of a long phase cost more than the rest of the point's work.
std::vector<NoiseType> identify_all(const std::vector<double>& x, const std::vector<std::size_t>& ms, int threads) {
  std::vector<NoiseType> ids(ms.size());
  std::vector<std::vector<double>> scratch(static_cast<std::size_t>(parallel_workers(ms.size(), threads)));
  parallel_for(ms.size(), threads,
               [&](std::size_t i, int w) { ids[i] = identify_noise(x, ms[i], scratch[static_cast<std::size_t>(w)]); });
  return ids;
}

// `phases` are consumed (overwritten by the variance sums); `rebuild(i, x)` writes stretch i's
// phase again for the rare factor the fixed-point pass hands back.
std::vector<AllanPoint> curve_of(std::vector<std::vector<double>>& phases, const AllanOptions& o, int threads,
                                 double tau0, const std::function<void(std::size_t, std::size_t)>& progress,
                                 const std::function<void(std::size_t, std::vector<double>&)>& rebuild) {
  std::size_t longest = 0;
  for (const auto& x : phases) longest = std::max(longest, x.size());
  const auto ms = averaging_factors(longest, o.statistic, o.grid);
  std::vector<VarianceSum> total(ms.size());
  std::vector<double> edf(ms.size(), 0.0);
  std::vector<int> alpha(ms.size(), 0);
  const auto& x_main =
      *std::max_element(phases.begin(), phases.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
  const std::vector<NoiseType> ids =
      o.fixed_alpha ? std::vector<NoiseType>(ms.size()) : identify_all(x_main, ms, threads);
  for (std::size_t i = 0; i < ms.size(); ++i) {
    alpha[i] = o.fixed_alpha ? *o.fixed_alpha : ids[i].alpha;
    if (!o.fixed_alpha && i > 0) {
      if (!ids[i].identified) alpha[i] = alpha[i - 1];  // too few points: inherit
      // The dominant type of a sum of power laws can only get redder with τ: σ²(τ) = Σ c_j τ^μ_j is
      // convex in log-log, so its slope μ (−α − 1 for the Allan family) never falls and α never
      // rises. A whiter type identified at long τ, from the lag-1 ACF of a few dozen averages, would
      // claim the EDF of white PM: on a 400 Hz, 22 min industrial-grade log (test_allan_motion.cpp)
      // α = 2 after −1 at τ = 40 s gave EDF 2.5e5 and a bias instability 26 % low with a 0.7 % σ.
      alpha[i] = std::min(alpha[i], alpha[i - 1]);
    }
    alpha[i] = std::max(alpha[i], 2 - 2 * difference_order(o.statistic));  // the EDF domain: α + 2d > 1
  }
  for (std::size_t p = 0; p < phases.size(); ++p) {
    std::vector<double>& x = phases[p];
    auto [sums, redo] = variance_sums_consuming(x, o.statistic, ms, threads, progress);
    if (!redo.empty()) {
      rebuild(p, x);
      std::vector<std::size_t> again;
      for (std::size_t i : redo) again.push_back(ms[i]);
      const auto exact = variance_sums(x, o.statistic, again, threads);
      for (std::size_t j = 0; j < redo.size(); ++j) sums[redo[j]] = exact[j];
    }
    for (std::size_t i = 0; i < ms.size(); ++i) {
      total[i].sum += sums[i].sum;
      total[i].terms += sums[i].terms;
      if (sums[i].terms > 0) edf[i] += edf_of(o.statistic, alpha[i], ms[i], x.size());  // independent stretches add
    }
  }
  std::vector<AllanPoint> pts;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    if (total[i].terms == 0) continue;
    AllanPoint p;
    p.m = ms[i];
    p.tau_s = static_cast<double>(ms[i]) * tau0;
    p.dev = deviation(total[i], o.statistic, ms[i], tau0);
    p.edf = edf[i];
    p.alpha = alpha[i];
    p.terms = total[i].terms;
    const Interval ci = chi2_interval(p.dev, p.edf, o.confidence);
    p.lo = ci.lo;
    p.hi = ci.hi;
    pts.push_back(p);
  }
  return pts;
}

// The fit's residuals are normalised to their spread, so a well-described curve has a reduced χ²
// near 1; the correlation inflation makes it smaller. Ten times that is a misfit.
constexpr double kPoorFitChi2 = 10.0;

std::string seconds(double s) {
  char buf[64];
  if (s >= 7200)
    std::snprintf(buf, sizeof buf, "%.3g h", s / 3600);
  else if (s >= 100)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}

// How long to record so that term t dominates at τ ≤ T/10 given the others as measured.
std::string how_long_for(const NoiseFit& fit, Term t, double tau_max) {
  for (double tau = tau_max; tau < tau_max * 1e6; tau *= 1.25) {
    NoiseFit probe = fit;
    const double total = model_deviation(fit, tau);
    TermEstimate only = fit.terms[t];
    for (int j = 0; j < kTermCount; ++j) probe.terms[j].value = j == t ? std::max(only.hi, only.value) : 0.0;
    if (model_deviation(probe, tau) >= 0.7 * total && t != kQuantization)
      return "record at least " + seconds(10.0 * tau);
  }
  return t == kQuantization ? "record at a higher rate (quantization shows at the shortest tau)" : "record much longer";
}

}  // namespace

std::string axis_name(Channel c) {
  static const char* kNames[] = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
  return kNames[static_cast<int>(c)];
}

AllanResult characterize_noise(const ImuLog& log, const AllanOptions& o) {
  return characterize_noise(view_of(log), o, log.source);
}

namespace {

// What one axis contributes: its curve and fit, or the reason it was skipped, with its notes.
struct AxisOutcome {
  std::optional<AxisResult> axis;
  bool stuck = false;
  std::optional<double> warmup_end_s;
  std::vector<std::string> notes;
};

// How one axis' samples become phase: increments are already phase steps, rates are scaled by τ0
// (uniform within a stretch); `read` copies them out of a log read with read(2), else empty.
struct PhaseSource {
  const double* y = nullptr;
  double scale = 1.0;
  std::function<void(const double*, std::size_t, double*)> read;
};

// The phase of every stretch of 8 samples or more, in `buffers` (reused across axes: give them
// back), and the stretch each belongs to.
struct StretchPhases {
  std::vector<std::vector<double>> x;
  std::vector<std::size_t> stretch;
};

StretchPhases phases_of(const LogView& log, Channel ch, const DataCheck& c, const PhaseSource& src,
                        std::vector<std::vector<double>>& buffers) {
  StretchPhases out;
  const KnownSum& known = log.channel_sum[static_cast<int>(ch)];
  for (std::size_t i = 0; i < c.stretches.size(); ++i) {
    const auto& s = c.stretches[i];
    if (s.end - s.begin < 8) continue;
    const std::size_t n = s.end - s.begin;
    const std::optional<double> sum =
        known.covers(src.y + s.begin, n) ? std::optional<double>(known.sum) : std::nullopt;
    phase_into(src.y + s.begin, n, src.scale, buffers[i], sum, src.read);
    out.x.push_back(std::move(buffers[i]));
    out.stretch.push_back(i);
  }
  return out;
}

// The deviation curve of the axis from its stretches' phases, the buffers given back after.
std::vector<AllanPoint> axis_curve(const DataCheck& c, const AllanOptions& o, int threads, const PhaseSource& src,
                                   StretchPhases& phases, std::vector<std::vector<double>>& buffers,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto rebuild = [&](std::size_t p, std::vector<double>& x) {
    const Stretch& s = c.stretches[phases.stretch[p]];
    phase_into(src.y + s.begin, s.end - s.begin, src.scale, x, std::nullopt, src.read);
  };
  std::vector<AllanPoint> points = curve_of(phases.x, o, threads, c.tau0_s, progress, rebuild);
  for (std::size_t j = 0; j < phases.x.size(); ++j)
    buffers[phases.stretch[j]] = std::move(phases.x[j]);  // for the next axis
  return points;
}

// A rejected model is looked at for a spectral line: of the data characterized (with motion, its
// longest rest stretch).
std::optional<double> spectral_line_of(const LogView& log, const double* y, const DataCheck& c) {
  Stretch longest{0, log.size};
  if (c.motion.moving_stretches > 0) {
    longest = {0, 0};
    for (const Stretch& s : c.stretches)
      if (s.end - s.begin > longest.end - longest.begin) longest = s;
  }
  return spectral_line(y + longest.begin, longest.end - longest.begin, c.tau0_s);
}

// The noise model of a curve of three points or more, and the terms the options require.
void fit_axis(const LogView& log, const double* y, bool increments, const DataCheck& c, const AllanOptions& o,
              AxisResult& a) {
  NoiseFitOptions fit = o.fit;
  fit.confidence = o.confidence;
  a.fit = fit_noise_terms(a.points, fit);
  a.read_offs = ieee_read_offs(a.points);
  a.model_rejected = a.fit.reduced_chi2 > kPoorFitChi2;
  if (a.model_rejected && !increments) a.spectral_line_hz = spectral_line_of(log, y, c);
  for (Term t : o.required) {
    if (!a.fit.terms[t].identifiable)
      throw InsufficientDataError(axis_name(a.channel) + ": the " + term_name(t) + " term cannot be resolved from " +
                                  seconds(c.duration_s) + " (" + a.fit.terms[t].note + "); " +
                                  how_long_for(a.fit, t, a.points.back().tau_s));
  }
}

// One axis from its samples to its fit. `phases` is the worker's reused buffer per stretch.
AxisOutcome analyse_axis(const LogView& log, Channel ch, const DataCheck& c, const AllanOptions& o, int threads,
                         std::vector<std::vector<double>>& phases,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  AxisOutcome out;
  PhaseSource src;
  src.y = log.channel[static_cast<int>(ch)];
  const std::size_t bytes = log.size * sizeof(double);
  // A log that copies with read(2) streams the phase that way: paging the whole channel in first
  // would only add it to the resident memory; the few samples read in place fault in alone.
  if (!log.copy) log.will_read(src.y, bytes);
  if (constant_channel(src.y, log.size)) {
    out.stuck = true;
    out.notes.push_back(axis_name(ch) + ": stuck: every sample is " + std::to_string(src.y[0]) +
                        " (a dead or disconnected sensor); not analysed");
    log.done_with(src.y, bytes);
    return out;
  }
  const bool increments = (static_cast<int>(ch) < 3 ? log.gyro_signal : log.accel_signal) == Signal::kIncrement;
  src.scale = increments ? 1.0 : c.tau0_s;
  const bool whole = c.stretches.size() == 1 && c.stretches[0].begin == 0 && c.stretches[0].end == log.size;
  const bool moved = c.motion.moving_stretches > 0;  // block means over motion say nothing of warm-up
  if (!increments && !whole && !moved) out.warmup_end_s = warmup_end(src.y, log.size, c.tau0_s);
  if (log.copy)
    src.read = [&log](const double* from, std::size_t count, double* into) {
      log.read_out(from, count * sizeof(double), into);
    };
  StretchPhases used = phases_of(log, ch, c, src, phases);
  if (!increments && whole && !used.x.empty()) out.warmup_end_s = warmup_end_from_phase(used.x[0], c.tau0_s);
  log.done_with(src.y, bytes);  // the phase holds what follows; a rejected model reads y again
  AxisResult a;
  a.channel = ch;
  a.points = axis_curve(c, o, threads, src, used, phases, progress);
  const std::size_t computed = a.points.size();
  drop_zero_deviations(a.points);
  if (computed >= 3 && a.points.size() < computed / 2) {
    out.stuck = true;
    out.notes.push_back(axis_name(ch) + ": stuck: the deviation is exactly zero at " +
                        std::to_string(computed - a.points.size()) + " of " + std::to_string(computed) +
                        " averaging times (a sensor that rarely changes value); not analysed");
    return out;
  }
  if (a.points.size() < 3)
    throw InsufficientDataError("only " + std::to_string(a.points.size()) + " averaging times fit in " +
                                seconds(c.duration_s) + ": record at least " + seconds(1000.0 * c.tau0_s));
  fit_axis(log, src.y, increments, c, o, a);
  out.axis = std::move(a);
  return out;
}

// The axes shared out over the threads, one axis per worker (each axis' serial parts, the phase,
// the noise identification and the fit, then overlap); with fewer axes than threads, the spare
// threads work inside each axis. Outcomes come back in axis order, whatever finished first.
std::vector<AxisOutcome> analyse_axes(const LogView& log, const std::vector<Channel>& axes, const DataCheck& c,
                                      const AllanOptions& o) {
  const int workers = parallel_workers(axes.size(), o.threads);
  const int inner = std::max(1, o.threads / workers);
  std::vector<AxisOutcome> out(axes.size());
  std::vector<double> fraction(axes.size(), 0.0);
  std::mutex report;
  std::vector<std::vector<std::vector<double>>> phases(
      static_cast<std::size_t>(workers),
      std::vector<std::vector<double>>(c.stretches.size()));  // reused across a worker's axes
  parallel_for(axes.size(), workers, [&](std::size_t i, int w) {
    auto progress = [&, i](std::size_t d, std::size_t n) {
      if (!o.progress) return;
      const std::lock_guard<std::mutex> lock(report);
      fraction[i] = static_cast<double>(d) / static_cast<double>(n);
      double sum = 0.0;
      for (double f : fraction) sum += f;
      o.progress(sum / static_cast<double>(axes.size()));
    };
    out[i] = analyse_axis(log, axes[i], c, o, inner, phases[static_cast<std::size_t>(w)], progress);
    progress(1, 1);
  });
  return out;
}

// The sample interval, the duration and the stretches between gaps.
void check_timing(const LogView& log, const AllanOptions& o, DataCheck& c) {
  log.will_read(log.t_ns, log.size * sizeof(std::int64_t));
  c.tau0_s = median_interval_s(log);
  c.duration_s = static_cast<double>(log.t_ns[log.size - 1] - log.t_ns[0]) * 1e-9 + c.tau0_s;
  c.stretches = contiguous_stretches(log, c.tau0_s, o.gap_factor);
  log.done_with(log.t_ns, log.size * sizeof(std::int64_t));
  if (c.stretches.size() > 1)
    c.notes.push_back(std::to_string(c.stretches.size() - 1) +
                      " gaps: computed per contiguous stretch and combined (never across a gap)");
}

// Why a moving log's rest cannot be characterized, and what to record instead.
std::string too_little_rest(const DataCheck& c, double edf, std::size_t longest, const std::string& source) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "%s: the log moves (%zu moving stretches, static %.1f %% of the time, by the static/moving test of "
                "inspect) and its rest is too little for Allan analysis: %.4g s in %zu stretches, the longest %.4g s; "
                "the analysis needs two decades of tau above the sample interval (up to %.4g s) known to 22 %% "
                "(EDF %.0f there; the rest gives %.3g): record at rest, in stretches of %.4g s or more",
                source.empty() ? "the log" : source.c_str(), c.motion.moving_stretches,
                100.0 * c.motion.static_fraction, c.motion.rest_s, c.stretches.size(),
                static_cast<double>(longest) * c.tau0_s, static_cast<double>(kNeededFactor) * c.tau0_s, kNeededEdf, edf,
                static_cast<double>(8 * kNeededFactor) * c.tau0_s);
  return buf;
}

// Allan assumes a static log: what moves is left out, the rest combined as across gaps. Throws
// InsufficientDataError when the rest is too little.
void exclude_motion(const LogView& log, const AllanOptions& o, const std::string& source, DataCheck& c) {
  const std::vector<Stretch> moving = moving_samples(log, c.motion);
  c.motion.rest_s = c.duration_s;
  if (moving.empty()) return;
  c.stretches = rest_of(c.stretches, moving);
  std::size_t rest = 0, longest = 0;
  for (const Stretch& s : c.stretches) {
    rest += s.end - s.begin;
    longest = std::max(longest, s.end - s.begin);
  }
  c.motion.rest_s = static_cast<double>(rest) * c.tau0_s;
  const double edf = rest_edf(c.stretches, o.statistic);
  if (edf < kNeededEdf) throw InsufficientDataError(too_little_rest(c, edf, longest, source));
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "motion: the log moves (%zu moving stretches, static %.1f %% of the time, by the static/moving test of "
                "inspect): characterized over its %zu rest stretches only, %.4g s of %.4g s, combined as across gaps",
                c.motion.moving_stretches, 100.0 * c.motion.static_fraction, c.stretches.size(), c.motion.rest_s,
                c.duration_s);
  c.notes.push_back(buf);
}

std::vector<Channel> channels_to_analyse(const LogView& log, const AllanOptions& o, const std::string& source) {
  std::vector<Channel> axes;
  for (int ch = 0; ch < kChannelCount; ++ch) {
    if (log.has(static_cast<Channel>(ch)) && o.channels[static_cast<std::size_t>(ch)])
      axes.push_back(static_cast<Channel>(ch));
  }
  if (axes.empty()) throw InputError(source, 0, 0, "no channel left to analyse");
  return axes;
}

// The axes' outcomes into the result, in axis order: the fitted axes, the stuck ones and the
// latest warm-up of any.
void collect(std::vector<AxisOutcome>& outcomes, const std::vector<Channel>& axes, AllanResult& r) {
  DataCheck& c = r.check;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    AxisOutcome& a = outcomes[i];
    if (a.warmup_end_s) c.warmup_end_s = std::max(c.warmup_end_s.value_or(0.0), *a.warmup_end_s);
    if (a.stuck) c.stuck.push_back(axes[i]);
    c.notes.insert(c.notes.end(), a.notes.begin(), a.notes.end());
    if (a.axis) r.axes.push_back(std::move(*a.axis));
  }
}

// A curve the five IEEE terms cannot follow (a hump from periodic motion, a disturbed base) must
// not pass for a sensor's noise model: what leads instead, and the likely cause.
std::string rejection_note(const AxisResult& a) {
  std::string note = axis_name(a.channel) + ": the IEEE 952 model is rejected (reduced chi2 " +
                     std::to_string(static_cast<long>(a.fit.reduced_chi2)) + "): the values read off the curve lead";
  if (a.read_offs.bias_instability)
    note += " (bias instability from the floor at tau = " + seconds(a.read_offs.tau_at_minimum_s) + ")";
  if (a.spectral_line_hz) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "; a spectral line at %.4g Hz shows periodic motion or vibration",
                  *a.spectral_line_hz);
    note += buf;
  } else {
    note +=
        "; no spectral line, so not periodic motion: warm-up, temperature drift, bias steps or a disturbed base are "
        "the usual causes";
  }
  return note;
}

// For humans: the τ range, the warm-up, every rejected model and every main term left unresolved.
void add_result_notes(AllanResult& r) {
  DataCheck& c = r.check;
  c.notes.push_back("tau from " + seconds(c.tau_min_s) + " to " + seconds(c.tau_max_s) + " (" +
                    std::to_string(r.axes.front().points.size()) + " values)");
  if (c.warmup_end_s)
    c.notes.push_back("warm-up transient in the first " + seconds(*c.warmup_end_s) + ": trim it with --start " +
                      std::to_string(static_cast<long>(std::ceil(*c.warmup_end_s))));
  for (const auto& a : r.axes) {
    if (a.model_rejected) c.notes.push_back(rejection_note(a));
    for (int t = 0; t < kTermCount; ++t) {
      if (!a.fit.terms[t].identifiable && (t == kWhite || t == kBiasInstability || t == kRandomWalk))
        c.notes.push_back(axis_name(a.channel) + " " + term_name(static_cast<Term>(t)) + ": " + a.fit.terms[t].note +
                          "; " + how_long_for(a.fit, static_cast<Term>(t), a.points.back().tau_s));
    }
  }
}

}  // namespace

AllanResult characterize_noise(const LogView& log, const AllanOptions& o, const std::string& source) {
  if (log.gyro_signal == Signal::kCounts || log.accel_signal == Signal::kCounts)
    throw InputError(source, 0, 0, "raw counts: give a --profile with the sensitivity, or calibrate first");
  if (!is_confidence_level(o.confidence))
    throw std::invalid_argument(
        "AllanOptions.confidence must be one of kConfidenceLevels (kOneSigma, 0.9, 0.95, 0.99)");
  if (log.size < 32)
    throw InsufficientDataError("the log holds " + std::to_string(log.size) +
                                " samples; Allan analysis needs thousands");
  AllanResult r;
  r.statistic = o.statistic;
  r.confidence = o.confidence;
  check_timing(log, o, r.check);
  r.sample_rate_hz = 1.0 / r.check.tau0_s;
  exclude_motion(log, o, source, r.check);
  const std::vector<Channel> axes = channels_to_analyse(log, o, source);
  std::vector<AxisOutcome> outcomes = analyse_axes(log, axes, r.check, o);
  collect(outcomes, axes, r);
  if (r.axes.empty())
    throw InsufficientDataError((source.empty() ? std::string("the log") : source) +
                                ": every channel is stuck (constant): nothing to characterize");
  r.check.tau_min_s = r.axes.front().points.front().tau_s;
  r.check.tau_max_s = r.axes.front().points.back().tau_s;
  add_result_notes(r);
  return r;
}

const char* spec_verdict_name(SpecVerdict v) {
  switch (v) {
    case SpecVerdict::kPass:
      return "PASS";
    case SpecVerdict::kMarginal:
      return "MARGINAL";
    case SpecVerdict::kFail:
      return "FAIL";
  }
  return "?";
}

namespace {

const AllanPoint& nearest(const std::vector<AllanPoint>& pts, double tau) {
  return *std::min_element(pts.begin(), pts.end(), [&](const AllanPoint& a, const AllanPoint& b) {
    return std::abs(std::log(a.tau_s / tau)) < std::abs(std::log(b.tau_s / tau));
  });
}

}  // namespace

Headline headline(const AxisResult& a, Term term) {
  const TermEstimate& t = a.fit.terms[term];
  Headline h{t.identifiable ? t.value : t.hi, t.identifiable ? t.lo : 0.0, t.hi, t.identifiable};
  if (!a.model_rejected) return h;
  const ReadOffs& r = a.read_offs;
  if (term == kBiasInstability) {
    // The flat floor σ_min = 0.664 B bounds B whatever else the curve holds (IEEE 952 C.4).
    const AllanPoint& m = nearest(a.points, r.tau_at_minimum_s);
    h = {m.dev / kFlickerFloor, r.minimum_is_interior ? m.lo / kFlickerFloor : 0.0, m.hi / kFlickerFloor,
         r.minimum_is_interior,
         (r.minimum_is_interior ? "read off the floor at tau = " : "upper bound from the lowest point, tau = ") +
             seconds(m.tau_s)};
  } else if (term == kWhite && r.white) {
    const AllanPoint& p = nearest(a.points, 1.0);
    h = {*r.white, *r.white * p.lo / p.dev, *r.white * p.hi / p.dev, true, "read off the -1/2 slope (at tau = 1 s)"};
  } else if (term == kRandomWalk && r.random_walk) {
    const AllanPoint& p = nearest(a.points, 3.0);
    h = {*r.random_walk, *r.random_walk * p.lo / p.dev, *r.random_walk * p.hi / p.dev, true,
         "read off the +1/2 slope (at tau = 3 s)"};
  } else {
    h.source = "IEEE 952 fit (model rejected: indicative only)";
    h.identifiable = false;
    h.lo = 0.0;
  }
  return h;
}

std::vector<SpecLine> spec_check(const AllanResult& r, const NoiseSpec& spec) {
  std::vector<SpecLine> out;
  for (const auto& a : r.axes) {
    const bool gyro = static_cast<int>(a.channel) < 3;
    const std::pair<Term, double> limits[] = {
        {kWhite, gyro ? spec.gyro_arw : spec.accel_vrw},
        {kBiasInstability, gyro ? spec.gyro_bias_instability : spec.accel_bias_instability},
        {kRandomWalk, gyro ? spec.gyro_rate_random_walk : spec.accel_rate_random_walk}};
    for (const auto& [term, limit] : limits) {
      if (!(limit > 0.0)) continue;
      const Headline h = headline(a, term);
      SpecLine l{axis_name(a.channel), term,  h.value,        h.lo,    h.hi, limit, r.confidence,
                 SpecVerdict::kFail,   false, h.identifiable, h.source};
      // An unresolved term is only bounded from above: within spec if even the bound is.
      if (h.hi <= limit)
        l.verdict = SpecVerdict::kPass;
      else if (!h.identifiable || h.lo <= limit)
        l.verdict = SpecVerdict::kMarginal;
      l.pass = l.verdict == SpecVerdict::kPass;
      out.push_back(l);
    }
  }
  return out;
}

double SpecLine::margin() const { return limit > 0.0 ? limit / std::max(measured, 1e-300) - 1.0 : 0.0; }

FilterNoise filter_noise(const AllanResult& r) {
  FilterNoise out;
  for (const AxisResult& a : r.axes) {
    TriadFilterNoise& t = static_cast<int>(a.channel) < 3 ? out.gyro : out.accel;
    t.present = true;
    const TermEstimate& w = a.fit.terms[kWhite];
    const TermEstimate& k = a.fit.terms[kRandomWalk];
    t.white = std::max(t.white, w.identifiable ? w.value : w.hi);
    t.white_bounded = t.white_bounded || !w.identifiable;
    t.random_walk = std::max(t.random_walk, k.identifiable ? k.value : k.hi);
    t.random_walk_bounded = t.random_walk_bounded || !k.identifiable;
    // A rejected model is indicative only: where the curve's own slopes read higher (the headline
    // and the spec check use them), a filter given the fit would trust the sensor too much.
    if (a.model_rejected && a.read_offs.white) t.white = std::max(t.white, *a.read_offs.white);
    if (a.model_rejected && a.read_offs.random_walk) t.random_walk = std::max(t.random_walk, *a.read_offs.random_walk);
  }
  return out;
}

Validation validate(const AllanOptions& o) {
  if (o.grid.per_decade < 1 || o.grid.per_decade > 100) return OptionProblem{"grid.per_decade", "must lie in 1..100"};
  if (o.threads < 1 || o.threads > 64) return OptionProblem{"threads", "must lie in 1..64"};
  if (o.fixed_alpha && (*o.fixed_alpha < -2 || *o.fixed_alpha > 2))
    return OptionProblem{"fixed_alpha", "must lie in -2..2"};
  if (!is_confidence_level(o.confidence))
    return OptionProblem{"confidence", "must be one of " + confidence_levels_text() + " (0.68: 1 sigma)"};
  return check_range("gap_factor", o.gap_factor, 1.0, 1e6);
}

}  // namespace inswb::calib
