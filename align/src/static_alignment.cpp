#include <inswb/align/static_alignment.hpp>
#include <inswb/devices/calibration.hpp>
#include <inswb/devices/error.hpp>

#include <algorithm>

namespace inswb::align {
namespace {

constexpr int kMaxTaps = 100001;

std::string unobservable_message(const Feasibility& f, const SourcedFineModel& m) {
  return "heading is not observable: " + f.reason +
         (m.gyro_bias_defaulted ? "; the gyro bias prior is the consumer grade's because nothing else was given "
                                  "(give --grade, --profile, --noise or --calibration)"
                                : "") +
         " (--force-heading gives a result flagged heading_observable: false)";
}

}  // namespace

Validation validate(const AlignmentOptions& o) {
  if (!(o.coarse.window_s > 0.0) || !std::isfinite(o.coarse.window_s)) return OptionProblem{"coarse.window_s", "must be positive"};
  if (!(o.coarse.threshold_rad > 0.0) || !std::isfinite(o.coarse.threshold_rad)) return OptionProblem{"coarse.threshold_rad", "must be positive"};
  if (auto p = check_range("coarse.fixed_duration_s", o.coarse.fixed_duration_s, 0.0, 1e7, true)) return p;
  if (auto p = check_range("inertial_duration_s", o.inertial_duration_s, 0.0, 1e7, true)) return p;
  if (auto p = check_range("fine_duration_s", o.fine_duration_s, 0.0, 1e7, true)) return p;
  if (auto p = check_range("cutoff_hz", o.cutoff_hz, 0.0, 1e6, true)) return p;
  if (o.taps < 3 || o.taps > static_cast<std::size_t>(kMaxTaps) || o.taps % 2 == 0)
    return OptionProblem{"taps", "must be odd and lie in 3..100001 (got " + std::to_string(o.taps) + ")"};
  if (auto p = check_range("fine.update_rate_hz", o.fine.update_rate_hz, 0.0, 100.0)) return p;
  if (!(o.fine.zupt_sigma_mps > 0.0) || !std::isfinite(o.fine.zupt_sigma_mps)) return OptionProblem{"fine.zupt_sigma_mps", "must be positive"};
  if (auto p = check_range("disturbance_factor", o.disturbance_factor, 1.0, 1e6, true)) return p;
  return std::nullopt;
}

Feasibility predict(const FineModel& m, const SiteReference& site, std::vector<double> times) {
  for (double& t : times) t = std::max(t, 1e-3);
  FeasibilityInput fi;
  fi.lat_rad = site.position.lat_rad;
  fi.g_mps2 = site.g_mps2;
  fi.gyro_bias = m.gyro.bias_sigma;
  fi.arw = m.gyro.white;
  fi.accel_bias = m.accel.bias_sigma;
  fi.vrw = m.accel.white;
  return predict_alignment(fi, times);
}

StaticAlignment align_static(ImuLog log, const SiteReference& site, const StaticAlignmentInputs& in, const AlignmentOptions& options) {
  if (const Validation p = validate(options)) throw std::invalid_argument("AlignmentOptions." + p->option + " " + p->reason);
  if (!log.has_gyro() || !log.has_accel()) throw InputError(log.source, 0, 0, "alignment needs all six channels (gx..az)");
  if (log.size() < 3) throw InsufficientDataError(log.source + ": alignment needs more than two samples");
  log = to_rates(std::move(log));
  apply_calibrations(log, in.noise.calibrations);
  counts_to_nominal_si(log, in.noise.profile ? &*in.noise.profile : nullptr);  // a triad no calibration covered
  NoiseDescription noise = in.noise;
  if (noise.needs_log_noise()) noise.log_noise = white_noise_from_log(log);   // only when nothing else gives it

  StaticAlignment out;
  out.model = fine_model(noise);
  const double duration = static_cast<double>(log.t_ns.back() - log.t_ns.front()) * 1e-9;
  out.final_prediction = predict(out.model.model, site, {duration});
  out.heading_observable = out.final_prediction.heading_observable;
  if (!out.heading_observable && !in.force_heading) {
    out.status = AlignmentStatus::kHeadingUnobservable;
    out.message = unobservable_message(out.final_prediction, out.model);
    return out;
  }
  const double t0_s = static_cast<double>(log.t_ns.front()) * 1e-9;
  const std::string source = log.source;
  out.result = align_static(std::move(log), site, out.model.model, options);
  std::vector<double> coarse_times;
  for (const auto& s : out.result.coarse.history) coarse_times.push_back(s.t_s);
  out.coarse_prediction = predict(out.model.model, site, coarse_times);
  if (in.reference) {
    out.evaluation = evaluate(out.result, t0_s, *in.reference);
    if (out.evaluation->fine.samples == 0)
      throw InputError(in.reference->source, 0, 0, "the reference does not overlap the log's time span (times are in the log's clock)");
  }
  return out;
}

}  // namespace inswb::align
