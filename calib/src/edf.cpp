// Greenhall & Riley (2003) EDF. The generalized autocovariance of power-law phase noise is
// sw(t) (their Table, up to a constant), filtered by the averaging kernel (sx, F = m unmodified,
// F = 1 modified, F = ∞ its limit) and by the d-th difference (sz). The EDF is
//   1/edf = Σ_{|j|<J} (1 − |j|/M) sz(j/S)² / (M sz(0)²)   (the basic sum, J ≤ 100 terms),
// and beyond 100 terms the asymptotic form 1/edf = (a0 − a1/r)/r, r = M/S, whose coefficients
// a0 = 2∫₀^{d+1} sz∞(u)² du / sz∞(0)², a1 = 2∫₀^{d+1} u sz∞(u)² du / sz∞(0)² we integrate here
// (Gauss–Legendre) instead of tabulating. When r ≤ d + 1 the problem is rescaled to J = 100
// terms with stride J/r. Unmodified flicker and white PM (α = 1, 2) have no F = ∞ limit and
// are summed exactly with F = m. Checked against every Stable32 bound table in shared/data.
#include <array>
#include <cmath>
#include <cstdio>
#include <inswb/calib/confidence.hpp>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

namespace inswb::calib {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kJmax = 100;

double sw(double t, int alpha) {
  const double a = std::abs(t);
  switch (alpha) {
    case 2:
      return -a;
    case 1:
      return a == 0.0 ? 0.0 : t * t * std::log(a);
    case 0:
      return a * a * a;
    case -1:
      return a == 0.0 ? 0.0 : std::pow(t, 4) * std::log(a);
    case -2:
      return std::pow(a, 5);
    case -3:
      return a == 0.0 ? 0.0 : std::pow(t, 6) * std::log(a);
    case -4:
      return std::pow(a, 7);
    case -5:
      return a == 0.0 ? 0.0 : std::pow(t, 8) * std::log(a);
    case -6:
      return std::pow(a, 9);
    default:
      throw std::invalid_argument("greenhall_edf: alpha out of range");
  }
}

double sx(double t, double F, int alpha) {
  if (F == kInf) return sw(t, alpha + 2);
  return F * F * (2.0 * sw(t, alpha) - sw(t - 1.0 / F, alpha) - sw(t + 1.0 / F, alpha));
}

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

double sz(double t, double F, int alpha, int d) {
  double s = 0.0;
  for (int k = -d; k <= d; ++k) s += ((k & 1) ? -1.0 : 1.0) * binomial(2 * d, d + k) * sx(t + k, F, alpha);
  return s;
}

double basic_sum(double J, double M, double S, double F, int alpha, int d) {
  const double z0 = sz(0.0, F, alpha, d);
  double s = z0 * z0;
  const double zJ = sz(J / S, F, alpha, d);
  s += (1.0 - J / M) * zJ * zJ;
  for (long j = 1; j < static_cast<long>(J); ++j) {
    const double z = sz(static_cast<double>(j) / S, F, alpha, d);
    s += 2.0 * (1.0 - static_cast<double>(j) / M) * z * z;
  }
  return s;
}

std::array<double, 2> asymptotic_coefficients(int alpha, int d, double F) {
  static std::mutex lock;
  static std::map<std::array<int, 3>, std::array<double, 2>> cache;  // immutable once filled
  const std::array<int, 3> key{alpha, d, F == kInf ? 0 : 1};
  std::lock_guard<std::mutex> guard(lock);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  // 8-point Gauss–Legendre on 64 sub-intervals per unit: the integrands are piecewise
  // polynomials (times a logarithm), so this is exact to ~1e-12.
  static constexpr double kX[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                                   0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static constexpr double kW[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                   0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double i0 = 0.0, i1 = 0.0;
  const int per_unit = 64;
  for (int i = 0; i < (d + 1) * per_unit; ++i) {
    const double lo = static_cast<double>(i) / per_unit, half = 0.5 / per_unit;
    for (int q = 0; q < 8; ++q) {
      const double u = lo + half + kX[q] * half;
      const double z = sz(u, F, alpha, d);
      i0 += kW[q] * half * z * z;
      i1 += kW[q] * half * u * z * z;
    }
  }
  const double z0 = sz(0.0, F, alpha, d);
  const std::array<double, 2> c{2.0 * i0 / (z0 * z0), 2.0 * i1 / (z0 * z0)};
  cache[key] = c;
  return c;
}

}  // namespace

double greenhall_edf(int alpha, int d, std::size_t m_in, std::size_t n_phase, bool overlapping, bool modified) {
  if (alpha < -4 || alpha > 2 || alpha + 2 * d <= 1 || d < 1 || d > 3)
    throw std::invalid_argument("greenhall_edf: need -4 <= alpha <= 2, d in 1..3 and alpha + 2d > 1");
  const double m = static_cast<double>(m_in), N = static_cast<double>(n_phase);
  const double F = modified ? 1.0 : m;
  const double S = overlapping ? m : 1.0;
  const double L = m / F + m * d;
  const double M = 1.0 + std::floor(S * (N - L) / m);
  if (!(M >= 1.0)) throw std::invalid_argument("greenhall_edf: no term at this averaging factor");
  const double J = std::min(M, (d + 1) * S);
  const bool exact_only = !modified && alpha >= 1;
  // Beyond 10^6 terms (past every reference table; a 24 h log's long τ), the exact sum is
  // evaluated for m and N scaled down together and scaled back by M: for white and flicker PM
  // the EDF grows with the number of terms M at a fixed ratio r = M/S.
  constexpr double kExactMax = 1e6;
  if (exact_only && J > kExactMax) {
    const double c = kExactMax / J;
    const auto m_small = static_cast<std::size_t>(std::max(1.0, std::floor(m * c)));
    const auto n_small = static_cast<std::size_t>(std::ceil(N * static_cast<double>(m_small) / m));
    const double e_small = greenhall_edf(alpha, d, m_small, n_small, overlapping, modified);
    const double M_small = 1.0 + std::floor((overlapping ? static_cast<double>(m_small) : 1.0) *
                                            (static_cast<double>(n_small) - 1.0 - static_cast<double>(m_small) * d) /
                                            static_cast<double>(m_small));
    return e_small * M / M_small;
  }
  if (J <= kJmax || exact_only) {
    const double z0 = sz(0.0, F, alpha, d);
    return (z0 * z0 * M) / basic_sum(J, M, S, F, alpha, d);
  }
  const double F_limit = modified ? 1.0 : kInf;
  const double r = M / S;
  if (r > d + 1) {
    const auto a = asymptotic_coefficients(alpha, d, F_limit);
    return r / (a[0] - a[1] / r);
  }
  const double stride = kJmax / r;
  const double z0 = sz(0.0, F_limit, alpha, d);
  return (z0 * z0 * kJmax) / basic_sum(kJmax, kJmax, stride, F_limit, alpha, d);
}

double edf_of(Statistic s, int alpha, std::size_t m, std::size_t n_phase) {
  return greenhall_edf(alpha, difference_order(s), m, n_phase, is_overlapping(s), is_modified(s));
}

double gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {  // series (Abramowitz & Stegun 6.5.29)
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-17) break;
    }
    return sum * std::exp(log_prefactor);
  }
  // Continued fraction for Q = 1 − P (A&S 6.5.31), modified Lentz.
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, dd = 1.0 / b, h = dd;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    dd = an * dd + b;
    if (std::abs(dd) < tiny) dd = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    dd = 1.0 / dd;
    const double delta = dd * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefactor) * h;
}

namespace {

// z with Φ(z) = p: Newton on std::erfc, monotone from 0 (Φ is convex below 0, concave above).
double normal_quantile(double p) {
  double z = 0.0;
  for (int i = 0; i < 100; ++i) {
    constexpr double kInvSqrt2Pi = 0.39894228040143268;  // 1/√(2π)
    const double step = (0.5 * std::erfc(-z * std::sqrt(0.5)) - p) / (kInvSqrt2Pi * std::exp(-0.5 * z * z));
    z -= step;
    if (!(std::abs(step) > 1e-12 * (1.0 + std::abs(z)))) break;
  }
  return z;
}

}  // namespace

double chi2_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) throw std::invalid_argument("chi2_quantile: need 0 < p < 1 and dof > 0");
  const double a = dof / 2.0, log_gamma_a = std::lgamma(a);
  // P(a, x/2) rises monotonically in x; its slope is the χ² density.
  const auto density = [&](double x) { return 0.5 * std::exp((a - 1.0) * std::log(0.5 * x) - 0.5 * x - log_gamma_a); };
  // Newton from the Wilson-Hilferty approximation (Johnson, Kotz & Balakrishnan, Continuous
  // Univariate Distributions 1, eq. 18.24), each step kept inside the bracket the evaluations
  // build (halving, or doubling while there is no upper end, where a step would leave it): three
  // or four evaluations where bisection to 1e-15 took fifty, and at a large dof each costs
  // thousands of series terms (most of an Allan run's confidence intervals).
  const double c = 2.0 / (9.0 * dof);
  const double wh = dof * std::pow(1.0 - c + normal_quantile(p) * std::sqrt(c), 3);
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  double x = wh > 0.0 ? wh : 0.5 * dof;
  for (int i = 0; i < 400; ++i) {
    const double f = gamma_p(a, x / 2.0) - p;
    (f < 0.0 ? lo : hi) = x;
    const double slope = density(x);
    double next = slope > 0.0 ? x - f / slope : std::numeric_limits<double>::quiet_NaN();  // NaN: not a step
    if (!(next > lo && next < hi)) next = std::isinf(hi) ? 2.0 * std::max(x, 1.0) : 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-15 * x || (hi - lo <= 1e-15 * hi && !std::isinf(hi))) return next;
    x = next;
  }
  return x;
}

Interval chi2_interval(double dev, double edf, double confidence) {
  const double tail = 0.5 * (1.0 - confidence);
  return {dev * std::sqrt(edf / chi2_quantile(1.0 - tail, edf)), dev * std::sqrt(edf / chi2_quantile(tail, edf))};
}

std::optional<double> confidence_level(double nominal) {
  if (nominal == 0.68) return kOneSigma;
  if (is_confidence_level(nominal)) return nominal;
  return std::nullopt;
}

bool is_confidence_level(double level) {
  for (const double l : kConfidenceLevels)
    if (level == l) return true;
  return false;
}

std::string confidence_levels_text() { return "0.68, 0.90, 0.95, 0.99"; }

std::string confidence_label(double level) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100.0 * level);  // kOneSigma: "68 %"
  return b;
}

std::string confidence_word(double level) {
  if (level == kOneSigma) return "0.68";
  char b[32];
  std::snprintf(b, sizeof b, "%.15g", level);
  return b;
}

double two_sided_z(double level) {
  // At 1σ by definition: computing it would move the default bounds by the last bit.
  if (level == kOneSigma) return 1.0;
  return normal_quantile(0.5 * (1.0 + level));
}

NoiseType identify_noise(const std::vector<double>& x, std::size_t m) {
  std::vector<double> scratch;
  return identify_noise(x, m, scratch);
}

NoiseType identify_noise(const std::vector<double>& x, std::size_t m, std::vector<double>& z) {
  NoiseType out;
  if (m == 0 || x.size() < 2 * m + 1) return out;
  // Frequency averages over m: (x_{(j+1)m} − x_{jm}) / m. The lag-1 ACF of 2^18 of them is
  // known to ±0.002 (1/√N), far finer than the ±0.25 steps between noise types, so longer series
  // are cut there (strided reads of a 24 h, 600 Hz phase would otherwise cost seconds per axis).
  constexpr std::size_t kMaxPoints = std::size_t{1} << 18;
  const std::size_t count = std::min(kMaxPoints, (x.size() - 1) / m);
  z.resize(count);  // reused across calls: no zeroing and no fresh pages for each factor
  for (std::size_t j = 0; j < count; ++j) z[j] = (x[(j + 1) * m] - x[j * m]) / static_cast<double>(m);
  out.identified = z.size() > 30;
  for (int d = 0;; ++d) {
    if (z.size() < 3) break;
    double mean = 0.0;
    for (double v : z) mean += v;
    mean /= static_cast<double>(z.size());
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      den += (z[i] - mean) * (z[i] - mean);
      if (i + 1 < z.size()) num += (z[i] - mean) * (z[i + 1] - mean);
    }
    const double r1 = den > 0.0 ? num / den : 0.0;
    const double delta = r1 / (1.0 + r1);
    if (delta < 0.25 || d >= 2) {
      out.alpha_estimate = -2.0 * (delta + d);
      out.alpha = static_cast<int>(-std::lround(2.0 * delta)) - 2 * d;
      out.alpha = std::max(-4, std::min(2, out.alpha));
      return out;
    }
    for (std::size_t i = 0; i + 1 < z.size(); ++i) z[i] = z[i + 1] - z[i];
    z.pop_back();
  }
  out.identified = false;
  return out;
}

}  // namespace inswb::calib
