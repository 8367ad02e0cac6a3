#include <algorithm>
#include <cstdio>
#include <inswb/align/static_alignment.hpp>
#include <inswb/devices/calibration.hpp>
#include <inswb/devices/error.hpp>

namespace inswb::align {
namespace {

constexpr int kMaxTaps = 100001;

std::string unobservable_message(const Feasibility& f, const SourcedFineModel& m, const DataGyroBias& d) {
  std::string why = f.reason;
  if (d.used) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "; the mean gyro rate puts the bias at %.3g deg/s (norm), known only to within the Earth rate",
                  d.bias.norm() * 57.29577951308232);
    why += b;
    if (d.prior_violated) why += ", far beyond the prior's " + m.gyro_bias_source;
  }
  if (m.gyro_bias_defaulted)
    why +=
        "; the bias priors are the consumer grade's because nothing else was given (give --grade, --profile, --noise "
        "or --calibration)";
  return "heading is not observable: " + why;
}

std::string divergence_message(const FineConsistency& c) {
  std::string m = "the fine alignment failed its own consistency test, so it gives no attitude:";
  for (const std::string& f : c.failures) m += " " + f + ";";
  m.back() = '.';
  return m + " Calibrate the unit (inswb calibrate), give its --noise or --profile, or check that the base was static.";
}

}  // namespace

Validation validate(const AlignmentOptions& o) {
  if (!(o.coarse.window_s > 0.0) || !std::isfinite(o.coarse.window_s))
    return OptionProblem{"coarse.window_s", "must be positive"};
  if (!(o.coarse.threshold_rad > 0.0) || !std::isfinite(o.coarse.threshold_rad))
    return OptionProblem{"coarse.threshold_rad", "must be positive"};
  if (auto p = check_range("coarse.fixed_duration_s", o.coarse.fixed_duration_s, 0.0, 1e7, true)) return p;
  if (auto p = check_range("inertial_duration_s", o.inertial_duration_s, 0.0, 1e7, true)) return p;
  if (auto p = check_range("fine_duration_s", o.fine_duration_s, 0.0, 1e7, true)) return p;
  if (o.cutoff_hz)
    if (auto p = check_range("cutoff_hz", *o.cutoff_hz, 0.0, 1e6, true)) return p;
  if (o.taps && (*o.taps < 3 || *o.taps > static_cast<std::size_t>(kMaxTaps) || *o.taps % 2 == 0))
    return OptionProblem{"taps", "must be odd and lie in 3..100001 (got " + std::to_string(*o.taps) + ")"};
  if (auto p = check_range("fine.update_rate_hz", o.fine.update_rate_hz, 0.0, 100.0)) return p;
  if (!(o.fine.zupt_sigma_mps > 0.0) || !std::isfinite(o.fine.zupt_sigma_mps))
    return OptionProblem{"fine.zupt_sigma_mps", "must be positive"};
  if (auto p = check_range("disturbance_factor", o.disturbance_factor, 1.0, 1e6, true)) return p;
  return std::nullopt;
}

StaticAlignment align_static(ImuLog log, const SiteReference& site, const StaticAlignmentInputs& in,
                             const AlignmentOptions& options) {
  if (const Validation p = validate(options))
    throw std::invalid_argument("AlignmentOptions." + p->option + " " + p->reason);
  if (!log.has_gyro() || !log.has_accel())
    throw InputError(log.source, 0, 0, "alignment needs all six channels (gx..az)");
  if (log.size() < 3) throw InsufficientDataError(log.source + ": alignment needs more than two samples");
  log = to_rates(std::move(log));
  apply_calibrations(log, in.noise.calibrations);
  counts_to_nominal_si(log, in.noise.profile ? &*in.noise.profile : nullptr);  // a triad no calibration covered
  NoiseDescription noise = in.noise;
  if (noise.needs_log_noise()) noise.log_noise = white_noise_from_log(log);  // only when nothing else gives it

  StaticAlignment out;
  out.model = fine_model(noise);
  const double duration = static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9;
  const double t0_s = static_cast<double>(log.t_ns.front()) * 1e-9;
  out.result = align_static(std::move(log), site, out.model.model, options);
  const AlignmentResult& r = out.result;
  out.final_prediction = predict(r.model_used, site, {duration});
  out.heading_observable = out.final_prediction.heading_observable;
  if (!r.fine.consistency.ok) {
    out.status = AlignmentStatus::kDiverged;
    out.message = divergence_message(r.fine.consistency);
  } else if (!out.heading_observable) {
    out.status = AlignmentStatus::kLevelled;
    out.message = unobservable_message(out.final_prediction, out.model, r.gyro_bias_start);
    out.heading_forced = in.force_heading;
  }
  out.sigma_rad = r.fine.euler_sigma_rad;
  // No filter on a static base beats the bias floor (notes/alignment-limits.md): the EKF's heading
  // σ is its own, but never below that.
  const double floor = std::min(out.final_prediction.heading_bias_floor_rad, kUniformHeadingSigmaRad);
  out.sigma_rad.z() = std::min(std::max(out.sigma_rad.z(), floor), kUniformHeadingSigmaRad);
  std::vector<double> coarse_times;
  for (const auto& s : out.result.coarse.history) coarse_times.push_back(s.t_s);
  out.coarse_prediction = predict(r.model_used, site, coarse_times);
  if (in.reference) {
    out.evaluation = evaluate(out.result, t0_s, *in.reference);
    if (out.evaluation->fine.samples == 0)
      throw InputError(in.reference->source, 0, 0,
                       "the reference does not overlap the log's time span (times are in the log's clock)");
  }
  return out;
}

}  // namespace inswb::align
