#include <algorithm>
#include <cmath>
#include <inswb/align/evaluation.hpp>
#include <inswb/align/pipeline.hpp>
#include <stdexcept>

namespace inswb::align {
namespace {

AngleStats stats_of(const std::vector<double>& e) {
  AngleStats s;
  if (e.empty()) return s;
  double sum = 0.0;
  for (double v : e) {
    sum += v;
    if (std::abs(v) > std::abs(s.max_rad)) s.max_rad = v;
  }
  s.mean_rad = sum / static_cast<double>(e.size());
  double var = 0.0;
  for (double v : e) var += (v - s.mean_rad) * (v - s.mean_rad);
  s.std_rad = std::sqrt(var / static_cast<double>(e.size()));
  s.rmse_rad = std::sqrt(s.mean_rad * s.mean_rad + s.std_rad * s.std_rad);
  return s;
}

}  // namespace

std::optional<EulerZyx> reference_at(const ReferenceAttitude& ref, double t) {
  if (ref.t_s.empty()) return std::nullopt;
  if (ref.t_s.size() == 1) return ref.euler_nb.front();
  if (t < ref.t_s.front() || t > ref.t_s.back()) return std::nullopt;
  const auto it = std::upper_bound(ref.t_s.begin(), ref.t_s.end(), t);
  const std::size_t i = static_cast<std::size_t>(
      std::clamp<std::ptrdiff_t>(it - ref.t_s.begin(), 1, static_cast<std::ptrdiff_t>(ref.t_s.size()) - 1));
  const double u = (t - ref.t_s[i - 1]) / (ref.t_s[i] - ref.t_s[i - 1]);
  const EulerZyx& a = ref.euler_nb[i - 1];
  const EulerZyx& b = ref.euler_nb[i];
  return EulerZyx{a.roll_rad + u * wrap_pi(b.roll_rad - a.roll_rad), a.pitch_rad + u * (b.pitch_rad - a.pitch_rad),
                  a.yaw_rad + u * wrap_pi(b.yaw_rad - a.yaw_rad)};
}

AttitudeErrors evaluate_attitude(const std::vector<double>& t, const std::vector<EulerZyx>& est,
                                 const ReferenceAttitude& ref) {
  if (t.size() != est.size()) throw std::invalid_argument("evaluate_attitude: one time per estimate");
  if (ref.t_s.empty()) throw std::invalid_argument("evaluate_attitude: empty reference");
  std::vector<double> er, ep, ey;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const std::optional<EulerZyx> at = reference_at(ref, t[k]);
    if (!at) continue;
    const EulerZyx& r = *at;
    er.push_back(wrap_pi(est[k].roll_rad - r.roll_rad));
    ep.push_back(wrap_pi(est[k].pitch_rad - r.pitch_rad));
    ey.push_back(wrap_pi(est[k].yaw_rad - r.yaw_rad));
  }
  AttitudeErrors out;
  out.roll = stats_of(er);
  out.pitch = stats_of(ep);
  out.yaw = stats_of(ey);
  out.samples = er.size();
  return out;
}

namespace {

std::vector<EulerZyx> errors_of(const std::vector<double>& t, const std::vector<EulerZyx>& est, double t0,
                                const ReferenceAttitude& ref) {
  std::vector<EulerZyx> out;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const std::optional<EulerZyx> r = reference_at(ref, t0 + t[k]);
    if (!r) {
      out.push_back({NAN, NAN, NAN});
      continue;
    }
    out.push_back({wrap_pi(est[k].roll_rad - r->roll_rad), wrap_pi(est[k].pitch_rad - r->pitch_rad),
                   wrap_pi(est[k].yaw_rad - r->yaw_rad)});
  }
  return out;
}

}  // namespace

ReferenceEvaluation evaluate(const AlignmentResult& r, double t0, const ReferenceAttitude& ref) {
  ReferenceEvaluation e;
  std::vector<double> tc, tf;
  std::vector<EulerZyx> ec, ef;
  for (const auto& s : r.coarse.history) {
    tc.push_back(s.t_s);
    ec.push_back(s.euler_nb);
  }
  for (const auto& s : r.fine.history) {
    tf.push_back(s.t_s);
    ef.push_back(s.euler_nb);
  }
  const auto shift = [t0](std::vector<double> t) {
    for (double& v : t) v += t0;
    return t;
  };
  e.coarse = evaluate_attitude(shift(tc), ec, ref);
  e.fine = evaluate_attitude(shift(tf), ef, ref);
  e.coarse_errors = errors_of(tc, ec, t0, ref);
  e.fine_errors = errors_of(tf, ef, t0, ref);
  e.final_error = e.fine_errors.empty() ? EulerZyx{NAN, NAN, NAN} : e.fine_errors.back();
  return e;
}

}  // namespace inswb::align
