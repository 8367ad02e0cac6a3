// The radix select against std::nth_element on the values it must reproduce exactly: noise with
// ties, values packed within a few ulps (every pass used), negatives and signed zeros, integers.
#include <gtest/gtest.h>

#include <algorithm>
#include <inswb/devices/imu_log.hpp>
#include <inswb/devices/rank_select.hpp>
#include <random>

namespace inswb {
namespace {

double nth(std::vector<double> v, std::size_t rank) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(rank), v.end());
  return v[rank];
}

void expect_ranks(const std::vector<double>& v) {
  for (std::size_t rank : {std::size_t{0}, v.size() / 3, v.size() / 2, v.size() - 1}) {
    const double got = from_ordered_key(select_key(v.size(), rank, [&v](std::size_t i) { return ordered_key(v[i]); }));
    EXPECT_EQ(got, nth(v, rank)) << "n " << v.size() << " rank " << rank;
  }
}

TEST(RankSelect, OrderedKeyKeepsTheOrderOfDoubles) {
  const std::vector<double> xs = {-INFINITY,          -1e300, -2.5,    -1e-310, -0.0, 0.0, 1e-310, 1.0,
                                  1.0000000000000002, 3e300,  INFINITY};
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    EXPECT_LT(ordered_key(xs[i]), ordered_key(xs[i + 1])) << xs[i];
    EXPECT_EQ(from_ordered_key(ordered_key(xs[i])), xs[i]);
  }
  EXPECT_LT(ordered_key(std::int64_t{-5}), ordered_key(std::int64_t{3}));
}

TEST(RankSelect, EqualsNthElement) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t n : {1u, 2u, 3u, 1000u, 40'000u, 300'001u}) {
    std::vector<double> noise(n), ties(n), packed(n), mixed(n);
    for (std::size_t i = 0; i < n; ++i) {
      noise[i] = g(rng);
      ties[i] = std::round(4.0 * g(rng)) / 4.0;                       // few distinct values
      packed[i] = 9.80665 + static_cast<double>(rng() % 64) * 1e-15;  // within a few ulps: all four passes
      mixed[i] = (i % 5 == 0) ? -0.0 : (i % 5 == 1 ? 0.0 : -g(rng));
    }
    expect_ranks(noise);
    expect_ranks(ties);
    expect_ranks(packed);
    expect_ranks(mixed);
  }
  EXPECT_THROW(select_key(3, 3, [](std::size_t) { return std::uint64_t{0}; }), std::invalid_argument);
}

TEST(RankSelect, AMisleadingSampleFallsBackToTheExactSelect) {
  const std::size_t n = std::size_t{1} << 20;  // a sampling stride of 16
  std::vector<double> periodic(n), crowded(n);
  for (std::size_t i = 0; i < n; ++i) {
    periodic[i] = i % 16 == 0 ? 0.0 : 1.0 + static_cast<double>(i) * 1e-9;  // the sample sees zeros only
    crowded[i] = i % 16 == 0 ? static_cast<double>(i) / n
                             : 0.5 + static_cast<double>(i % 977) * 1e-12;  // most of it inside the bracket
  }
  expect_ranks(periodic);
  expect_ranks(crowded);
}

TEST(RankSelect, MedianIntervalOfAJitteredLogWithAGap) {
  ImuLog log;
  std::mt19937_64 rng(7);
  std::int64_t t = 1'700'000'000'000'000'000;  // a Unix epoch in ns: keys far from zero
  for (int k = 0; k < 100'000; ++k) {
    log.t_ns.push_back(t);
    t += 1'666'667 + static_cast<std::int64_t>(rng() % 2001) - 1000 + (k == 5000 ? 3'000'000'000 : 0);
  }
  std::vector<std::int64_t> dt;
  for (std::size_t k = 1; k < log.t_ns.size(); ++k) dt.push_back(log.t_ns[k] - log.t_ns[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  EXPECT_EQ(median_dt_s(log), static_cast<double>(dt[dt.size() / 2]) * 1e-9);
  EXPECT_EQ(median_dt_s(log.t_ns.data(), 3),
            static_cast<double>(std::max(log.t_ns[1] - log.t_ns[0], log.t_ns[2] - log.t_ns[1])) * 1e-9);
}

TEST(ToRates, InPlaceEqualsTheCopy) {
  ImuLog log;
  log.gyro_signal = Signal::kIncrement;
  log.accel_signal = Signal::kRate;
  for (int k = 0; k < 50; ++k) {
    log.t_ns.push_back(k * 10'000'000 + (k % 3) * 1000);
    for (int c = 0; c < kChannelCount; ++c) log.channel[c].push_back(0.001 * (k + c));
  }
  const ImuLog copied = to_rates(log);
  const ImuLog moved = to_rates(ImuLog(log));
  EXPECT_EQ(moved.gyro_signal, Signal::kRate);
  for (int c = 0; c < kChannelCount; ++c) EXPECT_EQ(moved.channel[c], copied.channel[c]) << c;
  EXPECT_DOUBLE_EQ(copied.channel[0][2], 0.002 / (0.01 + 1e-6));  // an increment over its own interval (10.001 ms)
  EXPECT_EQ(copied.channel[3], log.channel[3]);                   // rates untouched
  ImuLog holder;
  EXPECT_EQ(&as_rates(copied, holder), &copied);  // rates: no copy
}

}  // namespace
}  // namespace inswb
