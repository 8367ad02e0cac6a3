// The deviations and their confidence against NIST SP 1065 (NBS14) and the Stable32 tables in
// shared/data/allan (its README explains each table and the tolerances used here).
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/calib/allan.hpp>
#include <inswb/calib/confidence.hpp>
#include <map>

#include "reference_data.hpp"
#include "shared_data.hpp"

namespace inswb::calib {
namespace {

using testsupport::read_stable32;
using testsupport::read_values;

constexpr double kNistTol = 1e-6;      // NIST SP 1065 values, 7 significant digits
constexpr double kStable32Tol = 1e-4;  // Stable32 prints 5 significant digits
constexpr double kBoundTol = 1e-3;     // Stable32 CI bounds (README)
constexpr double kOcxoTol = 2e-3;      // the OCXO run did not see exactly the same numbers (README quirk)

std::vector<double> phase_of_frequency(const std::vector<double>& y, double tau0) {
  std::vector<double> x(y.size() + 1, 0.0);
  long double acc = 0.0L;
  for (std::size_t k = 0; k < y.size(); ++k) x[k + 1] = static_cast<double>(acc += y[k] * tau0);
  return x;
}

double dev_at(const std::vector<double>& x, Statistic s, std::size_t m, double tau0) {
  return deviation(variance_sums(x, s, {m})[0], s, m, tau0);
}

Statistic statistic_named(const std::string& n) {
  static const std::map<std::string, Statistic> k = {{"adev", Statistic::kAdev}, {"oadev", Statistic::kOadev},
                                                     {"mdev", Statistic::kMdev}, {"tdev", Statistic::kTdev},
                                                     {"hdev", Statistic::kHdev}, {"ohdev", Statistic::kOhdev}};
  return k.at(n);
}

TEST(AllanReference, Nbs14TenPointPhaseAndFrequency) {
  INSWB_SHARED_DATA_OR_SKIP(phase_file, "allan/nbs14_10pt_phase.txt");
  const auto x = read_values(phase_file);
  const auto xf = phase_of_frequency(read_values(testsupport::shared_data_dir() / "allan/nbs14_10pt_freq.txt"), 1.0);
  // NIST SP 1065 p. 107 (the data README's headline numbers).
  const std::map<std::string, std::pair<double, double>> expected = {
      {"adev", {91.22945, 115.8082}}, {"oadev", {91.22945, 85.95287}}, {"mdev", {91.22945, 74.78849}},
      {"hdev", {70.80608, 116.7980}}, {"tdev", {52.67135, 86.35831}},  {"ohdev", {70.80607, 85.61487}}};
  for (const auto& [name, v] : expected) {
    const Statistic s = statistic_named(name);
    for (const auto* data : {&x, &xf}) {
      EXPECT_NEAR(dev_at(*data, s, 1, 1.0) / v.first, 1.0, kNistTol) << name << " tau 1";
      EXPECT_NEAR(dev_at(*data, s, 2, 1.0) / v.second, 1.0, kNistTol) << name << " tau 2";
    }
  }
}

TEST(AllanReference, Nbs14ThousandPoint) {
  INSWB_SHARED_DATA_OR_SKIP(file, "allan/nbs14_1000pt_freq.txt");
  const auto y = read_values(file);
  ASSERT_EQ(y.size(), 1000u);
  const auto x = phase_from_rate(y.data(), y.size(), 1.0);  // the mean removed: no effect on differences
  const std::map<std::string, std::array<double, 3>> expected = {
      // NIST SP 1065 p. 108, tau 1, 10, 100
      {"adev", {2.922319e-01, 9.965736e-02, 3.897804e-02}}, {"oadev", {2.922319e-01, 9.159953e-02, 3.241343e-02}},
      {"mdev", {2.922319e-01, 6.172376e-02, 2.170921e-02}}, {"hdev", {2.943883e-01, 1.052754e-01, 3.910860e-02}},
      {"tdev", {1.687202e-01, 3.563623e-01, 1.253382e+00}}, {"ohdev", {2.943883e-01, 9.581083e-02, 3.237638e-02}}};
  for (const auto& [name, v] : expected) {
    const std::size_t ms[3] = {1, 10, 100};
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(dev_at(x, statistic_named(name), ms[i], 1.0) / v[i], 1.0, kNistTol) << name << " m " << ms[i];
  }
}

struct Table {
  const char* file;
  const char* data;
  bool frequency;  // the data are frequency values (converted to phase), else phase
  double tau0;
  double scale_offset;  // OCXO: y = (f − offset)/offset
  Statistic stat;
  double tol;
};

void check_table(const Table& t, bool check_bounds, bool check_noise_id) {
  const auto dir = testsupport::shared_data_dir() / "allan";
  auto values = read_values(dir / t.data);
  if (t.scale_offset != 0.0) {
    for (double& v : values) v = (v - t.scale_offset) / t.scale_offset;
  }
  const auto x = t.frequency ? phase_of_frequency(values, t.tau0) : values;
  const auto rows = read_stable32(dir / t.file);
  ASSERT_FALSE(rows.empty()) << t.file;
  std::vector<std::size_t> ms;
  for (const auto& r : rows) ms.push_back(r.af);
  const auto sums = variance_sums(x, t.stat, ms, 2);
  double worst_dev = 0.0, worst_bound = 0.0;
  int id_checked = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    EXPECT_NEAR(r.tau_s, static_cast<double>(r.af) * t.tau0, 1e-4 * r.tau_s) << t.file;
    if (t.stat != Statistic::kTdev && t.stat != Statistic::kMdev) {
      EXPECT_EQ(sums[i].terms, r.n) << t.file << " af " << r.af;
    }
    const double dev = deviation(sums[i], t.stat, r.af, t.tau0);
    worst_dev = std::max(worst_dev, std::abs(dev / r.sigma - 1.0));
    EXPECT_NEAR(dev / r.sigma, 1.0, t.tol) << t.file << " af " << r.af;
    if (check_bounds && r.sigma_min > 0.0) {
      const double edf = edf_of(t.stat, r.alpha, r.af, x.size());
      const Interval ci = chi2_interval(r.sigma, edf);
      worst_bound = std::max({worst_bound, std::abs(ci.lo / r.sigma_min - 1.0), std::abs(ci.hi / r.sigma_max - 1.0)});
      EXPECT_NEAR(ci.lo / r.sigma_min, 1.0, kBoundTol) << t.file << " af " << r.af << " edf " << edf;
      EXPECT_NEAR(ci.hi / r.sigma_max, 1.0, kBoundTol) << t.file << " af " << r.af << " edf " << edf;
    }
    if (check_noise_id && static_cast<double>(x.size()) / r.af > 30.0) {
      EXPECT_EQ(identify_noise(x, r.af).alpha, r.alpha) << t.file << " af " << r.af;
      ++id_checked;
    }
  }
  ::testing::Test::RecordProperty(std::string(t.file) + "_worst_dev", std::to_string(worst_dev));
  ::testing::Test::RecordProperty(std::string(t.file) + "_worst_bound", std::to_string(worst_bound));
  if (check_noise_id) {
    EXPECT_GT(id_checked, 5) << t.file;
  }
}

TEST(AllanReference, Stable32PhaseDatEveryStatisticOctaveWithBoundsAndAllTau) {
  INSWB_SHARED_DATA_OR_SKIP(file, "allan/phasedat_phase.txt");
  for (const char* s : {"adev", "oadev", "mdev", "tdev", "hdev", "ohdev"}) {
    const std::string octave = std::string("phasedat_") + s + "_octave.csv",
                      all = std::string("phasedat_") + s + "_all.csv";
    check_table({octave.c_str(), "phasedat_phase.txt", false, 1.0, 0.0, statistic_named(s), kStable32Tol}, true, false);
    check_table({all.c_str(), "phasedat_phase.txt", false, 1.0, 0.0, statistic_named(s), kStable32Tol}, false, false);
  }
}

TEST(AllanReference, Stable32GpsWithNoiseIdAndBounds) {
  INSWB_SHARED_DATA_OR_SKIP(file, "allan/gps_1pps_phase.txt.gz");
  check_table({"gps_adev_decade.csv", "gps_1pps_phase.txt.gz", false, 1.0, 0.0, Statistic::kAdev, kStable32Tol}, true,
              false);
  check_table({"gps_oadev_octave.csv", "gps_1pps_phase.txt.gz", false, 1.0, 0.0, Statistic::kOadev, kStable32Tol}, true,
              true);
  for (const char* s : {"mdev", "tdev", "hdev", "ohdev"}) {
    const std::string f = std::string("gps_") + s + "_octave.csv";
    check_table({f.c_str(), "gps_1pps_phase.txt.gz", false, 1.0, 0.0, statistic_named(s), kStable32Tol}, true, false);
  }
}

TEST(AllanReference, Stable32OcxoFrequencyData) {
  INSWB_SHARED_DATA_OR_SKIP(file, "allan/ocxo_frequency_hz.txt");
  for (const char* s : {"adev", "oadev", "mdev", "tdev", "hdev", "ohdev"}) {
    const std::string f = std::string("ocxo_") + s + "_octave.csv";
    check_table({f.c_str(), "ocxo_frequency_hz.txt", true, 1.0, 1e7, statistic_named(s), kOcxoTol}, true,
                std::string(s) == "oadev");
  }
}

TEST(AllanReference, Stable32PinkNoiseAtA42SecondInterval) {
  INSWB_SHARED_DATA_OR_SKIP(file, "allan/pink_frequency.txt");
  for (const char* s : {"adev", "oadev", "mdev", "tdev", "hdev", "ohdev"}) {
    const std::string f = std::string("pink_") + s + "_all_tau0_42s.csv";
    check_table({f.c_str(), "pink_frequency.txt", true, 42.0, 0.0, statistic_named(s), kStable32Tol}, false, false);
  }
  check_table({"pink_oadev_octave_tau0_1s.csv", "pink_frequency.txt", true, 1.0, 0.0, Statistic::kOadev, kStable32Tol},
              true, true);
}

TEST(AllanReference, SyntheticGyroRegressionAnchor) {
  INSWB_SHARED_DATA_OR_SKIP(file, "allan/synth_gyro_50hz.txt");
  const auto y = read_values(file);
  ASSERT_EQ(y.size(), 65536u);
  const auto x = phase_from_rate(y.data(), y.size(), 0.02);
  // allantools' OADEV of these printed values (synth_gyro_50hz_expected.csv, first rows).
  const std::pair<std::size_t, double> anchor[] = {{1, 7.1798979577e-04},
                                                   {2, 5.0933531249e-04},
                                                   {4, 3.6614797741e-04},
                                                   {64, 1.3074546915e-04},
                                                   {256, 1.1628778697e-04}};
  for (const auto& [m, v] : anchor) EXPECT_NEAR(dev_at(x, Statistic::kOadev, m, 0.02) / v, 1.0, 1e-9) << m;
}

TEST(Confidence, Chi2QuantilesAndGreenhallLimits) {
  // χ² quantiles (Abramowitz & Stegun Table 26.8): χ²_{0.5}(1) = 0.454936, χ²_{0.95}(10) = 18.3070.
  EXPECT_NEAR(chi2_quantile(0.5, 1.0), 0.454936423, 1e-8);
  EXPECT_NEAR(chi2_quantile(0.95, 10.0), 18.3070381, 1e-6);
  EXPECT_NEAR(chi2_quantile(0.1586552539, 2000.0), 2000.0 - std::sqrt(4000.0) * 0.9970, 2.0);  // normal limit
  EXPECT_NEAR(gamma_p(1.0, 2.0), 1.0 - std::exp(-2.0), 1e-15);
  // The tails of the same table, and the solver's own equation P(ν/2, q/2) = p from a fraction of
  // one degree of freedom to a 24 h log's millions, far into both tails.
  EXPECT_NEAR(chi2_quantile(0.005, 1.0), 3.927e-5, 0.001e-5);
  EXPECT_NEAR(chi2_quantile(0.995, 1.0), 7.879, 0.001);
  EXPECT_NEAR(chi2_quantile(0.001, 3.0), 0.02430, 0.00001);
  EXPECT_NEAR(chi2_quantile(0.999, 3.0), 16.266, 0.001);
  EXPECT_NEAR(chi2_quantile(0.01, 100.0), 70.065, 0.001);
  EXPECT_NEAR(chi2_quantile(0.99, 100.0), 135.807, 0.001);
  // P itself is no better than its prefactor exp(−x + a ln x − ln Γ(a)), whose terms of size
  // a(2 + ln a) cancel: a relative error of a few ε·a(2 + ln a), 2e-8 at ν = 5e6.
  for (double dof : {0.3, 1.0, 2.0, 3.0, 10.0, 1e3, 1e6, 5e6}) {
    const double a = dof / 2.0, conditioning = 4.0 * 2.2e-16 * (1.0 + a * (2.0 + std::abs(std::log(a))));
    for (double p : {1e-6, 5e-4, 0.1586552539, 0.5, 0.8413447461, 0.9995}) {
      const double q = chi2_quantile(p, dof);
      EXPECT_NEAR(gamma_p(a, q / 2.0), p, (conditioning + 1e-12) * std::min(p, 1.0 - p)) << dof << " " << p;
    }
  }
  // Properties of the EDF (Greenhall & Riley 2003): it falls with m, the overlapping estimator
  // has more degrees of freedom than the non-overlapping one, and for white FM and large N it is
  // proportional to N (the numbers themselves are pinned by the Stable32 bound tables above).
  double previous = 1e300;
  for (std::size_t m : {1u, 2u, 4u, 16u, 64u, 256u, 1024u}) {
    const double e = greenhall_edf(0, 2, m, 100001, true, false);
    EXPECT_LT(e, previous) << m;
    if (m == 1) {
      EXPECT_DOUBLE_EQ(e, greenhall_edf(0, 2, m, 100001, false, false));  // the same estimator at m = 1
    } else {
      EXPECT_GT(e, greenhall_edf(0, 2, m, 100001, false, false)) << m;
    }
    previous = e;
  }
  EXPECT_NEAR(greenhall_edf(0, 2, 8, 200001, true, false) / greenhall_edf(0, 2, 8, 100001, true, false), 2.0, 1e-3);
  EXPECT_THROW(greenhall_edf(-3, 2, 1, 100, true, false), std::invalid_argument);  // α + 2d ≤ 1
  EXPECT_THROW(greenhall_edf(0, 2, 60, 100, true, false), std::invalid_argument);  // no term
}

}  // namespace
}  // namespace inswb::calib

namespace inswb::calib {
namespace {

TEST(Confidence, TheIntervalAtEachLevelByHand) {
  // EDF 10 at 95 %: χ²_{0.025}(10) = 3.247, χ²_{0.975}(10) = 20.483 (A&S Table 26.8, to the table's
  // last digit, ±0.0005: ±8e-5 and ±1.3e-5 relative in the bound through the square root).
  const double dev = 2.0e-3;
  const Interval i95 = chi2_interval(dev, 10.0, 0.95);
  EXPECT_NEAR(i95.lo, dev * std::sqrt(10.0 / 20.483), dev * std::sqrt(10.0 / 20.483) * 0.5 * 0.0005 / 20.483);
  EXPECT_NEAR(i95.hi, dev * std::sqrt(10.0 / 3.247), dev * std::sqrt(10.0 / 3.247) * 0.5 * 0.0005 / 3.247);
  // 99 % at EDF 10: χ²_{0.005} = 2.156, χ²_{0.995} = 25.188 (same table).
  const Interval i99 = chi2_interval(dev, 10.0, 0.99);
  EXPECT_NEAR(i99.lo, dev * std::sqrt(10.0 / 25.188), dev * std::sqrt(10.0 / 25.188) * 0.5 * 0.0005 / 25.188);
  EXPECT_NEAR(i99.hi, dev * std::sqrt(10.0 / 2.156), dev * std::sqrt(10.0 / 2.156) * 0.5 * 0.0005 / 2.156);
  // The default is the 1σ level, bit for bit.
  const Interval d = chi2_interval(dev, 10.0), s = chi2_interval(dev, 10.0, kOneSigma);
  EXPECT_EQ(d.lo, s.lo);
  EXPECT_EQ(d.hi, s.hi);
  // Two-sided normal quantiles (A&S Table 26.1): 1.644854, 1.959964, 2.575829; 1 exactly at 1σ.
  EXPECT_EQ(two_sided_z(kOneSigma), 1.0);
  EXPECT_NEAR(two_sided_z(0.90), 1.644854, 1e-6);
  EXPECT_NEAR(two_sided_z(0.95), 1.959964, 1e-6);
  EXPECT_NEAR(two_sided_z(0.99), 2.575829, 1e-6);
  // The words: 0.68 names the 1σ level; nothing else is a level.
  EXPECT_EQ(confidence_level(0.68), kOneSigma);
  EXPECT_EQ(confidence_level(kOneSigma), kOneSigma);
  EXPECT_EQ(confidence_level(0.90), 0.9);
  EXPECT_EQ(confidence_level(0.95), 0.95);
  EXPECT_EQ(confidence_level(0.99), 0.99);
  for (const double other : {0.5, 0.683, 0.8, 0.975, 0.999, 95.0, 1.0, 0.0})
    EXPECT_FALSE(confidence_level(other).has_value()) << other;
  EXPECT_EQ(confidence_label(kOneSigma), "68 %");
  EXPECT_EQ(confidence_label(0.95), "95 %");
  EXPECT_EQ(confidence_word(kOneSigma), "0.68");
  EXPECT_EQ(confidence_word(0.9), "0.9");
}

TEST(Confidence, LongTauOfWhitePhaseNoiseStaysCheapAndContinuous) {
  // 24 h at 600 Hz: 51.84 M phase points. At m = 10^6 the exact sum would need 3·10^6 terms; the
  // scaled evaluation must agree with the exact one where both are affordable and be quick here.
  const double exact = greenhall_edf(2, 2, 300000, 15000000, true, false);   // 9·10^5 terms: exact
  const double scaled = greenhall_edf(2, 2, 400000, 20000000, true, false);  // 1.2·10^6 terms: scaled
  EXPECT_NEAR(scaled / exact, 20000000.0 / 15000000.0, 0.01 * 4.0 / 3.0);    // white PM: EDF ∝ M
  const double big = greenhall_edf(2, 2, 10000000, 51840000, true, false);
  EXPECT_GT(big, 0.0);
  EXPECT_TRUE(std::isfinite(big));
}

}  // namespace
}  // namespace inswb::calib
