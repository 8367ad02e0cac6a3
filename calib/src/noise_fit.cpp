#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <inswb/calib/noise_model.hpp>
#include <optional>
#include <stdexcept>

#include "solver_options.hpp"

namespace inswb::calib {
namespace {

constexpr double kFlickerFactor = 0.44127462553030;  // 2 ln 2 / π (IEEE 952 C.4)

// σ²(τ) = Σ_j p_j g_j(τ), p_j the squared coefficient: the terms' τ dependences.
std::array<double, kTermCount> basis(double tau) {
  return {3.0 / (tau * tau), 1.0 / tau, kFlickerFactor, tau / 3.0, tau * tau / 2.0};
}

// r = (ln σ²_model − (ln σ²_obs − b)) / s: for σ̂² = σ² χ²_ν/ν, ln(χ²_ν/ν) has mean
// b = ψ(ν/2) − ln(ν/2) ≈ −1/ν and spread s = √ψ′(ν/2) ≈ √(2/ν) (Bartlett & Kendall 1946), which
// matters at long τ, where ν is a few.
struct LogVarianceResidual {
  LogVarianceResidual(const std::array<double, kTermCount>& g_scaled, double log_var, double inv_sigma)
      : g(g_scaled), log_var(log_var), inv_sigma(inv_sigma) {}
  template <typename T>
  bool operator()(const T* q, T* r) const {
    T model = T(1e-300);
    for (int j = 0; j < kTermCount; ++j) model += q[j] * g[j];
    r[0] = (log(model) - log_var) * inv_sigma;
    return true;
  }
  std::array<double, kTermCount> g;
  double log_var, inv_sigma;
};

// Digamma and trigamma: recurrence up to x ≥ 6, then the asymptotic series (A&S 6.3.18, 6.4.12).
double digamma(double x) {
  double r = 0.0;
  for (; x < 6.0; x += 1.0) r -= 1.0 / x;
  const double f = 1.0 / (x * x);
  return r + std::log(x) - 0.5 / x - f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252 - f * (1.0 / 240 - f / 132))));
}
double trigamma(double x) {
  double r = 0.0;
  for (; x < 6.0; x += 1.0) r += 1.0 / (x * x);
  const double f = 1.0 / (x * x);
  return r + 1.0 / x + f / 2.0 + f / x * (1.0 / 6 - f * (1.0 / 30 - f * (1.0 / 42 - f / 30)));
}

// Neighbouring overlapping deviations are strongly correlated, so a WLS that treats them as
// independent claims too much. The statistical spread of every point is scaled by the number of
// grid points in kCorrelationSpan octaves (checked by seeded Monte Carlo coverage,
// tests/calib/test_noise_fit.cpp).
constexpr double kCorrelationSpan = 3.0;
// The IEEE 952 forms are asymptotic (the flicker floor holds for τ ≫ τ0, each slope away from
// the corners), so no σ² point is described by them better than about 2 % (1 % in σ): that floor
// is added to every point's spread, so that the huge EDF of the shortest τ cannot claim more.
constexpr double kModelAccuracy = 0.02;
// The flicker floor most of all: it is flat only for τ ≫ τ0, and how it bends near τ0 depends on
// how the device samples a band that reaches its Nyquist frequency. The simulator's (a
// point-sampled Gauss-Markov sum) lies above the floor by 33 % in σ² at m = 1, 11 % at 2, 5.5 % at
// 3 and 3 % at 4 (pure flicker, 2.4 M samples), which 0.33 m^-1.6 follows; interval means of an
// unlimited 1/f band lie on it. That error is one and the same at every short τ, so it is no
// independent scatter that a floor per point could hold: the fit is repeated with the flicker
// basis raised by it, and the shift of every term is added to its σ (a systematic). On a 1 Hz
// consumer log, where the flicker is 12 % of σ² at τ0, the white term came out 1.7 % high with a
// 0.85 % σ without it (test_allan_motion.cpp).
double flicker_form_excess(std::size_t m) {
  return 0.33 * std::pow(static_cast<double>(std::max<std::size_t>(m, 1)), -1.6);
}
double default_inflation(const std::vector<AllanPoint>& pts) {
  const double octaves = std::log2(pts.back().tau_s / pts.front().tau_s);
  const double per_octave = octaves > 0.0 ? std::max(1.0, static_cast<double>(pts.size() - 1) / octaves) : 1.0;
  return per_octave * kCorrelationSpan;
}

}  // namespace

const char* term_name(Term t) {
  static constexpr const char* kNames[] = {"quantization", "white", "bias_instability", "random_walk", "rate_ramp"};
  return kNames[t];
}

namespace {

struct Solved {
  std::array<double, kTermCount> p{};   // squared coefficients
  std::array<double, kTermCount> sd{};  // their 1σ, inflated
  ceres::Solver::Summary summary;
};

// One weighted least-squares solve with the terms in `free` adjustable and the others held at 0.
Solved solve(const std::vector<AllanPoint>& pts, const std::array<double, kTermCount>& scale,
             const std::array<bool, kTermCount>& free, double inflation, bool flicker_raised = false) {
  double q[kTermCount];
  for (int j = 0; j < kTermCount; ++j) q[j] = free[j] ? 0.2 : 0.0;
  ceres::Problem problem;
  for (const auto& p : pts) {
    std::array<double, kTermCount> g = basis(p.tau_s);
    if (flicker_raised) g[kBiasInstability] *= 1.0 + flicker_form_excess(p.m);
    for (int j = 0; j < kTermCount; ++j) g[j] *= scale[j];
    const double half_nu = 0.5 * std::max(p.edf, 1.0);
    auto* cost = new ceres::AutoDiffCostFunction<LogVarianceResidual, 1, kTermCount>(
        new LogVarianceResidual(g, std::log(p.dev * p.dev) - (digamma(half_nu) - std::log(half_nu)),
                                1.0 / std::sqrt(inflation * trigamma(half_nu) + kModelAccuracy * kModelAccuracy)));
    problem.AddResidualBlock(cost, nullptr, q);
  }
  std::vector<int> fixed;
  for (int j = 0; j < kTermCount; ++j) {
    if (!free[j]) fixed.push_back(j);
  }
  if (!fixed.empty()) problem.SetManifold(q, new ceres::SubsetManifold(kTermCount, fixed));
  for (int j = 0; j < kTermCount; ++j) problem.SetParameterLowerBound(q, j, 0.0);
  const ceres::Solver::Options so = detail::noise_fit_solver_options();
  Solved out;
  ceres::Solve(so, &problem, &out.summary);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance cov(co);
  double C[kTermCount * kTermCount] = {};
  const std::vector<std::pair<const double*, const double*>> blocks = {{q, q}};
  const bool have_cov = cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(q, q, C);
  for (int j = 0; j < kTermCount; ++j) {
    out.p[j] = q[j] * scale[j];
    out.sd[j] = have_cov ? std::sqrt(std::max(0.0, C[j * kTermCount + j])) * scale[j] : out.p[j];
  }
  return out;
}

bool dominates_somewhere(const std::vector<AllanPoint>& pts, const std::array<double, kTermCount>& p, int j) {
  for (const auto& pt : pts) {
    const auto g = basis(pt.tau_s);
    double total = 0.0;
    for (int i = 0; i < kTermCount; ++i) total += p[i] * g[i];
    if (total > 0.0 && p[j] * g[j] >= 0.5 * total) return true;
  }
  return false;
}

// Scale each term by the value that would explain the median point alone, so that Ceres
// works on numbers of order one whatever the sensor grade.
std::array<double, kTermCount> term_scales(const std::vector<AllanPoint>& pts) {
  std::array<double, kTermCount> scale{};
  for (int j = 0; j < kTermCount; ++j) {
    std::vector<double> s;
    for (const auto& p : pts) s.push_back(p.dev * p.dev / basis(p.tau_s)[j]);
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
    scale[j] = s[s.size() / 2];
  }
  return scale;
}

// The subset of terms chosen, if any qualifies, and the solver's iterations over all subsets.
struct ModelChoice {
  std::optional<Solved> best;
  std::array<bool, kTermCount> supported{};
  int iterations = 0;
};

// Model selection over all 31 subsets of terms: a spurious non-negative term can only take
// variance from the real ones (it biases them low), and two terms can share one feature (K
// and R the long-τ rise). Among the subsets whose every term dominates the model somewhere and
// lies more than 1σ from zero, the lowest AIC (χ² + 2k) wins. `full`: the fit of all five.
ModelChoice select_model(const std::vector<AllanPoint>& pts, const std::array<double, kTermCount>& scale,
                         double inflation, const Solved& full) {
  ModelChoice out;
  double best_aic = 1e300;
  for (unsigned mask = 1; mask < (1u << kTermCount); ++mask) {
    std::array<bool, kTermCount> free{};
    int k = 0;
    for (int j = 0; j < kTermCount; ++j) k += free[j] = (mask >> j) & 1u;
    Solved s = mask == (1u << kTermCount) - 1 ? full : solve(pts, scale, free, inflation);
    out.iterations += static_cast<int>(s.summary.iterations.size());
    bool valid = true;
    for (int j = 0; j < kTermCount && valid; ++j) {
      if (free[j]) valid = dominates_somewhere(pts, s.p, j) && s.p[j] > s.sd[j];
    }
    const double aic = 2.0 * s.summary.final_cost + 2.0 * k;
    if (valid && aic < best_aic) {
      best_aic = aic;
      out.best = s;
      out.supported = free;
    }
  }
  return out;
}

// The estimate of each term: from the chosen model when it supports the term, else from the full
// fit, with `hi` then an upper bound and a note saying why; bounds z σ wide.
void fill_terms(const std::vector<AllanPoint>& pts, const Solved& final_fit, const Solved& full_sys, const Solved& full,
                const std::array<bool, kTermCount>& supported, double z, NoiseFit& fit) {
  for (int j = 0; j < kTermCount; ++j) {
    TermEstimate& t = fit.terms[j];
    const Solved& src = supported[j] ? final_fit : full_sys;
    t.identifiable = supported[j];
    t.value = std::sqrt(std::max(0.0, src.p[j]));
    // The squared coefficient is Gaussian to the covariance's order: p ± z σ_p, z of the level.
    t.lo = std::sqrt(std::max(0.0, src.p[j] - z * src.sd[j]));
    t.hi = std::sqrt(std::max(0.0, src.p[j] + z * src.sd[j]));
    if (t.identifiable) continue;
    t.lo = 0.0;
    const bool dominant = dominates_somewhere(pts, full.p, j);
    t.note = !dominant ? "masked: below the other terms at every tau from " + std::to_string(pts.front().tau_s) +
                             " to " + std::to_string(pts.back().tau_s) + " s; hi is an upper bound"
                       : "not significant: within 1 sigma of zero; hi is an upper bound";
  }
}

}  // namespace

NoiseFit fit_noise_terms(const std::vector<AllanPoint>& pts, const NoiseFitOptions& options) {
  if (pts.size() < 3) throw std::invalid_argument("fit_noise_terms: needs at least 3 deviation points");
  if (!(options.confidence > 0.0 && options.confidence < 1.0))
    throw std::invalid_argument("fit_noise_terms: the confidence must lie in (0, 1)");
  const std::array<double, kTermCount> scale = term_scales(pts);
  const double inflation = options.covariance_inflation > 0.0 ? options.covariance_inflation : default_inflation(pts);
  std::array<bool, kTermCount> all;
  all.fill(true);
  const Solved full = solve(pts, scale, all, inflation);
  ModelChoice choice = select_model(pts, scale, inflation, full);
  std::array<bool, kTermCount>& supported = choice.supported;
  Solved final_fit = choice.best ? *choice.best : full;
  Solved full_sys = full;
  {  // the flicker form's systematic (above): the shift of each term when the form is raised
    const Solved raised_full = solve(pts, scale, all, inflation, true);
    const Solved raised = choice.best ? solve(pts, scale, supported, inflation, true) : raised_full;
    for (int j = 0; j < kTermCount; ++j) {
      final_fit.sd[j] = std::hypot(final_fit.sd[j], raised.p[j] - final_fit.p[j]);
      full_sys.sd[j] = std::hypot(full.sd[j], raised_full.p[j] - full.p[j]);
      supported[j] = supported[j] && final_fit.p[j] > final_fit.sd[j];  // still more than 1σ from zero
    }
  }
  NoiseFit fit;
  fit.iterations = choice.iterations;
  fit.converged = final_fit.summary.termination_type == ceres::CONVERGENCE;
  fit.solver = final_fit.summary.BriefReport();
  fit.reduced_chi2 =
      2.0 * final_fit.summary.final_cost / std::max<double>(1.0, static_cast<double>(pts.size()) - kTermCount);
  fill_terms(pts, final_fit, full_sys, full, supported, two_sided_z(options.confidence), fit);
  return fit;
}

double model_deviation(const NoiseFit& fit, double tau) {
  const auto g = basis(tau);
  double v = 0.0;
  for (int j = 0; j < kTermCount; ++j) v += fit.terms[j].value * fit.terms[j].value * g[j];
  return std::sqrt(v);
}

ReadOffs ieee_read_offs(const std::vector<AllanPoint>& pts) {
  ReadOffs r;
  if (pts.size() < 3) return r;
  std::size_t imin = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].dev < pts[imin].dev) imin = i;
  }
  r.tau_at_minimum_s = pts[imin].tau_s;
  r.minimum_is_interior = imin > 0 && imin + 1 < pts.size();
  if (r.minimum_is_interior) r.bias_instability = pts[imin].dev / kFlickerFloor;  // IEEE 952 C.4: flat at 0.664 B
  // Local log-log slopes from the neighbours; the ±½ regions give N at 1 s and K at 3 s.
  double sum_n = 0.0, sum_k = 0.0;
  int count_n = 0, count_k = 0;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double slope = std::log(pts[i + 1].dev / pts[i - 1].dev) / std::log(pts[i + 1].tau_s / pts[i - 1].tau_s);
    if (std::abs(slope + 0.5) < 0.1) {
      sum_n += std::log(pts[i].dev * std::sqrt(pts[i].tau_s));
      ++count_n;
    }
    if (std::abs(slope - 0.5) < 0.1) {
      sum_k += std::log(pts[i].dev * std::sqrt(3.0 / pts[i].tau_s));
      ++count_k;
    }
  }
  if (count_n) r.white = std::exp(sum_n / count_n);
  if (count_k) r.random_walk = std::exp(sum_k / count_k);
  return r;
}

}  // namespace inswb::calib
