#include <algorithm>
#include <cmath>
#include <inswb/align/model.hpp>
#include <inswb/devices/error.hpp>

namespace inswb::align {
namespace {

double rms(const Eigen::Vector3d& v) { return std::sqrt(v.squaredNorm() / 3.0); }

const TriadCalibration* calibration_of(const NoiseDescription& d, Triad t) {
  const TriadCalibration* found = nullptr;
  for (const auto& c : d.calibrations)
    if (c.triad == t) found = &c;
  return found;
}

struct BiasPrior {
  double sigma = 0.0;
  double scale_sigma = kDefaultScaleSigma;
  std::string source;
  bool defaulted = false;
};

BiasPrior grade_prior(const NoiseDescription& d, Triad t) {
  std::optional<Grade> known = d.grade;  // the user's, else the profile's
  if (!known && d.profile) known = d.profile->grade;
  const GradeFigures& g = grade_figures(known.value_or(Grade::kConsumer));
  BiasPrior p;
  p.sigma = t == Triad::kGyro ? g.gyro_bias_sigma : g.accel_bias_sigma;
  p.defaulted = !known;
  p.source = std::string("typical turn-on bias of the ") + g.name + " grade" +
             (p.defaulted ? " (nothing else known: the widest; give --grade, --profile or a calibration)" : "");
  return p;
}

BiasPrior bias_prior(const NoiseDescription& d, const TriadErrorModel& m, Triad t) {
  const NoiseSpec spec = d.profile ? d.profile->spec : NoiseSpec{};
  const double repeat = t == Triad::kGyro ? spec.gyro_bias_repeatability : spec.accel_bias_repeatability;
  const double flicker = kFlickerBiasFactor * m.bias_instability;
  BiasPrior p;
  const TriadCalibration* cal = calibration_of(d, t);
  if (cal && d.history) {
    const bool gyro = t == Triad::kGyro;
    const std::size_t n = gyro ? d.history->gyro_sessions : d.history->accel_sessions;
    const double r_hi = gyro ? d.history->gyro_bias_hi : d.history->accel_bias_hi;
    if (n >= kMinHistorySessions && r_hi > 0.0) {
      p.sigma = std::sqrt(std::pow(cal->bias_sigma_rms_si(), 2) + 2.0 * r_hi * r_hi);
      p.scale_sigma = std::max(cal->scale_factor_sigma_rms(), 1e-6);
      p.source =
          "calibration sigma and the unit's turn-on repeatability over " + std::to_string(n) + " sessions (history)";
      return p;
    }
  }
  if (cal) {
    p.sigma = std::hypot(cal->bias_sigma_rms_si(), flicker);
    p.scale_sigma = std::max(cal->scale_factor_sigma_rms(), 1e-6);
    p.source = "calibration sigma and bias instability";
  } else if (repeat > 0.0 || flicker > 0.0) {
    p.sigma = std::hypot(repeat, flicker);
    p.source = repeat > 0.0 ? "profile repeatability and bias instability" : "bias instability (2.5 B)";
  }
  return p.sigma > 0.0 ? p : grade_prior(d, t);
}

struct WhiteNoise {
  double value = 0.0;
  std::string source;
};

WhiteNoise white_noise(const NoiseDescription& d, Triad t) {
  const bool gyro = t == Triad::kGyro;
  const NoiseSpec spec = d.profile ? d.profile->spec : NoiseSpec{};
  const double file = d.measured ? d.measured->white(t) : 0.0;
  const double sheet = gyro ? spec.gyro_arw : spec.accel_vrw;
  if (file > 0.0) return {file, "noise.json"};
  if (sheet > 0.0) return {sheet, "profile spec sheet"};
  if (d.log_noise)
    return {rms(gyro ? d.log_noise->gyro_white : d.log_noise->accel_white),
            "estimated from the log itself (first differences)"};
  return {};
}

double rms_of(const std::vector<MeasuredAxis>& axes, Triad t, MeasuredTerm MeasuredAxis::*term) {
  double s = 0.0;
  int n = 0;
  for (const MeasuredAxis& a : axes) {
    if (a.triad != t) continue;
    const MeasuredTerm& m = a.*term;
    const double v = m.identifiable ? m.value : m.hi;
    s += v * v;
    ++n;
  }
  return n > 0 ? std::sqrt(s / n) : 0.0;
}

}  // namespace

double MeasuredNoise::white(Triad t) const { return rms_of(axes, t, &MeasuredAxis::white); }
double MeasuredNoise::bias_instability(Triad t) const { return rms_of(axes, t, &MeasuredAxis::bias_instability); }

bool NoiseDescription::needs_log_noise() const {
  const NoiseSpec spec = profile ? profile->spec : NoiseSpec{};
  const bool gyro = (measured && measured->white(Triad::kGyro) > 0.0) || spec.gyro_arw > 0.0;
  const bool accel = (measured && measured->white(Triad::kAccel) > 0.0) || spec.accel_vrw > 0.0;
  return !gyro || !accel;
}

std::string SourcedFineModel::summary() const {
  return "gyro white noise: " + gyro_white_source + "; accelerometer white noise: " + accel_white_source +
         "; gyro bias prior: " + gyro_bias_source + "; accelerometer bias prior: " + accel_bias_source;
}

SourcedFineModel fine_model(const NoiseDescription& d) {
  const NoiseSpec spec = d.profile ? d.profile->spec : NoiseSpec{};
  SourcedFineModel r;
  for (const Triad t : {Triad::kGyro, Triad::kAccel}) {
    const bool gyro = t == Triad::kGyro;
    TriadErrorModel& m = gyro ? r.model.gyro : r.model.accel;
    const WhiteNoise w = white_noise(d, t);
    if (!(w.value > 0.0))
      throw InputError(std::string("no ") + triad_name(t) +
                       " white noise: give --noise noise.json or a --profile with " + (gyro ? "arw_deg_rth" : "vrw"));
    m.white = w.value;
    const double bi_file = d.measured ? d.measured->bias_instability(t) : 0.0;
    m.bias_instability = bi_file > 0.0 ? bi_file : (gyro ? spec.gyro_bias_instability : spec.accel_bias_instability);
    const BiasPrior p = bias_prior(d, m, t);
    m.bias_sigma = p.sigma;
    m.scale_sigma = p.scale_sigma;
    (gyro ? r.gyro_white_source : r.accel_white_source) = w.source;
    (gyro ? r.gyro_bias_source : r.accel_bias_source) = p.source;
    if (gyro) r.gyro_bias_defaulted = p.defaulted;
  }
  return r;
}

}  // namespace inswb::align
