#include <cmath>
#include <inswb/calib/confidence.hpp>
#include <inswb/calib/repeatability.hpp>
#include <stdexcept>

namespace inswb::calib {
namespace {

constexpr double kLowerTail = 0.158655253931457;  // (1 − 0.6827) / 2: one-sigma tails

double remove_noise(double total, double noise) { return std::sqrt(std::max(0.0, total * total - noise * noise)); }

}  // namespace

Repeatability repeatability(const std::vector<double>& v, const std::vector<double>& sigmas) {
  if (!sigmas.empty() && sigmas.size() != v.size())
    throw std::invalid_argument("repeatability: one sigma per value, or none");
  Repeatability r;
  r.n = v.size();
  if (r.n == 0) {
    r.note = "no session";
    return r;
  }
  for (double x : v) r.mean += x / static_cast<double>(r.n);
  double s2 = 0.0;
  for (double sg : sigmas) r.measurement_sigma += sg * sg / static_cast<double>(sigmas.size());
  r.measurement_sigma = std::sqrt(r.measurement_sigma);
  if (r.n < 2) {
    r.note = "one session: the repeatability needs two or more";
    return r;
  }
  for (double x : v) s2 += (x - r.mean) * (x - r.mean) / static_cast<double>(r.n - 1);
  r.std = std::sqrt(s2);
  const double dof = static_cast<double>(r.n - 1);
  const double total_lo = r.std * std::sqrt(dof / chi2_quantile(1.0 - kLowerTail, dof));
  const double total_hi = r.std * std::sqrt(dof / chi2_quantile(kLowerTail, dof));
  r.value = remove_noise(r.std, r.measurement_sigma);
  r.lo = remove_noise(total_lo, r.measurement_sigma);
  r.hi = remove_noise(total_hi, r.measurement_sigma);
  r.determined = true;
  if (r.hi <= 0.0)
    r.note = "the sessions scatter no more than their own sigma: below the measurement noise";
  else if (r.n < 5)
    r.note = "few sessions: the bounds are wide";
  return r;
}

}  // namespace inswb::calib
