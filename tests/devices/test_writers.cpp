// Every writer round-trips through its reader; the binary layout is pinned byte by byte.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "shared_data.hpp"

namespace inswb {
namespace {

ImuLog example_log(Signal s) {
  SimulationConfig c;
  c.rate_hz = 100.0;
  c.t0_ns = 1'234'567'890'000'000'000LL;  // a GPS-like epoch: nanoseconds must survive
  c.site = {units::deg_to_rad(34.0), units::deg_to_rad(108.0), 380.0};
  c.duration_s = 3.0;
  c.gyro_noise.white = 1e-4;
  c.accel_noise.white = 1e-3;
  c.gyro_output = c.accel_output = s;
  return simulate(c).log;
}

Verdict finding_verdict(const InspectReport& r, const std::string& check) {
  for (const Finding& f : r.findings)
    if (f.check == check) return f.verdict;
  return Verdict::kSkipped;
}

class Writers : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = testsupport::temp_dir("writers");
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

TEST_F(Writers, CsvBinaryAndColumnsRoundTripExactly) {
  for (Signal s : {Signal::kRate, Signal::kIncrement}) {
    const ImuLog log = example_log(s);
    for (LogFormat f : {LogFormat::kCsv, LogFormat::kBinary}) {
      const auto p = dir_ / (std::string("x.") + (f == LogFormat::kCsv ? "csv" : "bin"));
      write_imu_log(log, p, f);
      const ImuLog back = read_imu_log(p, {});
      EXPECT_EQ(back.t_ns, log.t_ns);
      EXPECT_EQ(back.gyro_signal, s);
      for (int c = 0; c < kChannelCount; ++c) EXPECT_EQ(back.channel[c], log.channel[c]);  // shortest round-trip digits
    }
  }
  const ImuLog log = example_log(Signal::kRate);
  write_imu_log(log, dir_ / "x.txt", LogFormat::kColumns);
  ReadOptions o;
  o.columns = parse_column_spec("t,gx,gy,gz,ax,ay,az");
  EXPECT_EQ(read_imu_log(dir_ / "x.txt", o).channel[4], log.channel[4]);
}

TEST_F(Writers, KfGinsHoldsIncrements) {
  const ImuLog log = example_log(Signal::kRate);
  write_imu_log(log, dir_ / "k.txt", LogFormat::kKfGins);
  const ImuLog back = read_imu_log(dir_ / "k.txt", {});
  EXPECT_EQ(back.gyro_signal, Signal::kIncrement);
  for (std::size_t k = 0; k < log.size(); k += 50)
    EXPECT_NEAR(back[Channel::kAz][k], log[Channel::kAz][k] * 0.01, 1e-15);
}

TEST_F(Writers, PsinsCarriesTheQuantizationResidue) {
  const ImuLog log = example_log(Signal::kIncrement);
  WriteOptions o;
  o.psins_site = *log.site;
  write_imu_log(log, dir_ / "p.imu", LogFormat::kPsins, o);
  const ImuLog back = read_imu_log(dir_ / "p.imu", {});
  ASSERT_EQ(back.size(), log.size());
  EXPECT_EQ(back.t_ns, log.t_ns);
  // With the residue carried, the running sums never differ by more than one count.
  const double step = o.psins_accel_ug_s_per_count * 1e-6 * o.psins_g_mps2;
  double sum_true = 0, sum_back = 0, worst = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    sum_true += log[Channel::kAz][k];
    sum_back += back[Channel::kAz][k];
    worst = std::max(worst, std::abs(sum_true - sum_back));
  }
  EXPECT_LE(worst, 0.5 * step * (1 + 1e-9));
  EXPECT_NEAR(units::rad_to_deg(back.site->lat_rad), 34.0, 1e-8);
}

TEST_F(Writers, BinaryLayoutIsAsDocumented) {
  ImuLog log;
  log.t_ns = {10, 20};
  log[Channel::kGy] = {1.5, -2.0};
  log.gyro_signal = Signal::kIncrement;
  write_imu_log(log, dir_ / "b.bin", LogFormat::kBinary);
  std::ifstream in(dir_ / "b.bin", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 64u + 2 * 8 + 2 * 8);
  EXPECT_EQ(bytes.substr(0, 8), "INSWBLOG");
  EXPECT_EQ(bytes[8], 1);    // version, little-endian uint32
  EXPECT_EQ(bytes[12], 2);   // channel mask: bit 1 = gy
  EXPECT_EQ(bytes[16], 1);   // gyro signal: increment
  EXPECT_EQ(bytes[24], 2);   // sample count
  EXPECT_EQ(bytes[64], 10);  // t_ns[0]
  double v = 0;
  std::memcpy(&v, bytes.data() + 80 + 8, 8);
  EXPECT_EQ(v, -2.0);
}

TEST_F(Writers, TruncatedAndCorruptBinaryLogsAreRejected) {
  write_imu_log(example_log(Signal::kRate), dir_ / "t.bin", LogFormat::kBinary);
  std::filesystem::resize_file(dir_ / "t.bin", std::filesystem::file_size(dir_ / "t.bin") - 8);
  try {
    read_imu_log(dir_ / "t.bin", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(truncated)"), std::string::npos) << e.what();
  }
  testsupport::write_text(dir_ / "bad.bin", std::string(80, '\0'));
  EXPECT_THROW(read_imu_log(dir_ / "bad.bin", {}), InputError);
}

TEST_F(Writers, AMappedLogReadsTheSameAfterItsPagesAreDropped) {
  // More than 2^21 samples and an odd length, so page edges fall mid-array.
  ImuLog log;
  const std::size_t n = (std::size_t{1} << 21) + 4099;
  for (std::size_t k = 0; k < n; ++k) log.t_ns.push_back(static_cast<std::int64_t>(k) * 1'666'667);
  log[Channel::kGx].resize(n);
  log[Channel::kAz].resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    log[Channel::kGx][k] = 1e-3 * std::sin(0.001 * static_cast<double>(k));
    log[Channel::kAz][k] = -9.8 + 1e-6 * static_cast<double>(k % 1000);
  }
  write_imu_log(log, dir_ / "m.bin", LogFormat::kBinary);
  const MappedBinaryLog mapped(dir_ / "m.bin");
  const LogView& v = mapped.view();
  ASSERT_EQ(v.size, n);
  ASSERT_TRUE(v.residency);
  for (int pass = 0; pass < 2; ++pass) {  // dropped, then read back from the file; then paged in first
    if (pass == 0)
      v.done_with(v.channel[0], n * sizeof(double));
    else
      v.will_read(v.channel[0], n * sizeof(double));
    v.done_with(v.t_ns, n * sizeof(std::int64_t));
    for (std::size_t k = 0; k < n; k += 997) {
      ASSERT_EQ(v.t_ns[k], log.t_ns[k]) << k;
      ASSERT_EQ(v.channel[0][k], log[Channel::kGx][k]) << k;
      ASSERT_EQ(v.channel[5][k], log[Channel::kAz][k]) << k;
    }
    EXPECT_EQ(v.channel[5][n - 1], log[Channel::kAz][n - 1]);
  }
  EXPECT_FALSE(view_of(log).residency);  // an in-memory log has nothing to page
}

TEST_F(Writers, AMappedLogKnowsEachChannelsSumAndCopiesAnyRangeOfIt) {
  // More than one check piece (2^17 samples) and an odd tail; values of mixed magnitude.
  ImuLog log;
  const std::size_t n = 3 * (std::size_t{1} << 17) + 12345;
  for (std::size_t k = 0; k < n; ++k) log.t_ns.push_back(static_cast<std::int64_t>(k) * 1'666'667);
  log[Channel::kGy].resize(n);
  log[Channel::kAx].resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    log[Channel::kGy][k] = 1e-3 * std::cos(0.0007 * static_cast<double>(k)) + 1e-9 * static_cast<double>(k % 7);
    log[Channel::kAx][k] = 0.25 + 1e-5 * static_cast<double>(k % 1000);
  }
  write_imu_log(log, dir_ / "s.bin", LogFormat::kBinary);
  const MappedBinaryLog mapped(dir_ / "s.bin");
  const LogView& v = mapped.view();
  for (Channel c : {Channel::kGy, Channel::kAx}) {
    const KnownSum& known = v.channel_sum[static_cast<int>(c)];
    long double exact = 0.0L, magnitude = 0.0L;
    for (double y : log[c]) {
      exact += y;
      magnitude += std::abs(y);
    }
    ASSERT_TRUE(known.covers(v.channel[static_cast<int>(c)], n));
    // Pieces of 2^17 summed in eight lanes (2^14 terms each): at most 2^14 ε of Σ|y|.
    EXPECT_NEAR(known.sum, static_cast<double>(exact), static_cast<double>(magnitude) * 16384 * 2.3e-16);
    EXPECT_FALSE(known.covers(v.channel[static_cast<int>(c)] + 1, n - 1)) << "a shifted range is other samples";
    EXPECT_FALSE(known.covers(v.channel[static_cast<int>(c)], n - 1)) << "a shorter range is other samples";
  }
  EXPECT_FALSE(v.channel_sum[static_cast<int>(Channel::kGx)].covers(nullptr, 0)) << "an absent channel has no sum";
  EXPECT_FALSE(view_of(log).channel_sum[1].covers(log[Channel::kGy].data(), n)) << "an in-memory log computes none";
  ASSERT_TRUE(v.copy);
  std::vector<double> out(200'001);
  const double* from = v.channel[static_cast<int>(Channel::kAx)] + 99'999;  // not page-aligned
  v.read_out(from, out.size() * sizeof(double), out.data());
  for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k], log[Channel::kAx][99'999 + k]) << k;
}

TEST_F(Writers, InspectOnTheMappedLogGivesTheReportOfTheLogInMemory) {
  // Gyro increments (the SI conversion per interval and the first one's median), a rotation
  // (moving windows), a gap and more than one page-drop stride (2^21 samples) of 600 Hz data.
  SimulationConfig c;
  c.rate_hz = 600;
  c.site = {units::deg_to_rad(23.0), 0.0, 30.0};
  MotionSegment hold, rot;
  hold.duration_s = 1800.0;
  rot.kind = MotionSegment::Kind::kRotate;
  rot.axis_n = Eigen::Vector3d::UnitZ();
  rot.angle_rad = units::deg_to_rad(90);
  rot.rate_rad_s = units::deg_to_rad(30);
  c.motion.segments = {hold, rot, hold};
  c.gyro_noise.white = 1e-5;
  c.accel_noise.white = 1e-3;
  ImuLog log = simulate(c).log;
  for (std::size_t k = 1000; k < log.size(); ++k) log.t_ns[k] += 50'000'000;  // a 50 ms gap
  for (int a = 0; a < 3; ++a)
    for (std::size_t k = 0; k < log.size(); ++k) log.channel[a][k] *= 1.0 / 600.0;
  log.gyro_signal = Signal::kIncrement;
  log.site.reset();
  write_imu_log(log, dir_ / "i.bin", LogFormat::kBinary);
  const ImuLog back = read_imu_log(dir_ / "i.bin", ReadOptions{});
  const MappedBinaryLog mapped(dir_ / "i.bin");
  InspectOptions o;
  o.site = c.site;
  const InspectReport a = inspect(back, {}, o), b = inspect(mapped.view(), std::nullopt, 0, {}, o);
  ASSERT_GT(a.n_samples, (std::size_t{1} << 21) + 1);
  EXPECT_EQ(a.n_samples, b.n_samples);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.dt.median_s, b.dt.median_s);
  EXPECT_EQ(a.dt.std_s, b.dt.std_s);
  EXPECT_EQ(a.histogram.counts, b.histogram.counts);
  ASSERT_EQ(a.gaps.size(), 1u);
  EXPECT_EQ(b.gaps.size(), 1u);
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    EXPECT_EQ(a.channels[i].mean, b.channels[i].mean);
    EXPECT_EQ(a.channels[i].std, b.channels[i].std);
  }
  ASSERT_EQ(a.stretches.size(), 3u);  // static, the rotation, static
  ASSERT_EQ(a.stretches.size(), b.stretches.size());
  for (std::size_t i = 0; i < a.stretches.size(); ++i) EXPECT_EQ(a.stretches[i].t_end_s, b.stretches[i].t_end_s);
  EXPECT_EQ(a.rest.omega_rad_s, b.rest.omega_rad_s);
  EXPECT_EQ(a.rest.f_mps2, b.rest.f_mps2);
  ASSERT_EQ(a.findings.size(), b.findings.size());
  for (std::size_t i = 0; i < a.findings.size(); ++i) EXPECT_EQ(a.findings[i].message, b.findings[i].message);
  EXPECT_EQ(finding_verdict(a, "gyro_units"), Verdict::kPass);  // Earth rate through the increments
  EXPECT_TRUE(unit_check_failures(mapped.view(), std::nullopt, o).empty());
}

TEST_F(Writers, AMappedLogNamesItsFirstBadRecordAcrossChunks) {
  // Many check pieces (2^17 samples each) of gx and az; problems planted in late pieces, so that
  // the first one in file order must be picked out of what the threads found.
  ImuLog log;
  const std::size_t n = 2 * (std::size_t{1} << 21) + 1000;
  for (std::size_t k = 0; k < n; ++k) log.t_ns.push_back(static_cast<std::int64_t>(k) * 1'000'000);
  log[Channel::kGx].assign(n, 1e-5);
  log[Channel::kAz].assign(n, -9.8);
  write_imu_log(log, dir_ / "ok.bin", LogFormat::kBinary);
  const std::size_t gx = 64 + 8 * n, az = gx + 8 * n;  // byte offsets of the arrays
  auto patched = [&](const std::string& name, std::size_t offset, const void* value) {
    std::filesystem::copy_file(dir_ / "ok.bin", dir_ / name);
    std::fstream f(dir_ / name, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(offset));
    f.write(static_cast<const char*>(value), 8);
    return dir_ / name;
  };
  auto error_of = [](const std::filesystem::path& p) {
    try {
      const MappedBinaryLog m(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const double nan = std::nan(""), inf = INFINITY;
  const std::size_t late = 2 * (std::size_t{1} << 21) + 10, early = (std::size_t{1} << 21) + 5;
  EXPECT_THAT(error_of(patched("a.bin", az + 8 * early, &inf)),
              testing::HasSubstr("record " + std::to_string(early + 1) + ", channel az"));
  const std::filesystem::path two = patched("b.bin", az + 8 * early, &nan);
  {  // and gx later in its own array: gx is named first (channel order, as a sequential check)
    std::fstream f(two, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(gx + 8 * late));
    f.write(reinterpret_cast<const char*>(&nan), 8);
  }
  EXPECT_THAT(error_of(two), testing::HasSubstr("record " + std::to_string(late + 1) + ", channel gx"));
  const std::int64_t back = static_cast<std::int64_t>(late - 2) * 1'000'000;
  EXPECT_THAT(error_of(patched("c.bin", 64 + 8 * late, &back)),
              testing::HasSubstr("record " + std::to_string(late + 1) + ": time does not increase"));
  const std::int64_t far = std::int64_t{200} * 365 * 86400 * 1000000000;  // the last stamp 200 years on
  EXPECT_THAT(error_of(patched("d.bin", 64 + 8 * (n - 1), &far)),
              testing::HasSubstr("record " + std::to_string(n) + ": time does not increase, or lies"));
  EXPECT_EQ(error_of(dir_ / "ok.bin"), "no error");
}

TEST_F(Writers, AMappedLogNamesWhatIsWrongWithItsFileOrHeader) {
  // Each check of the mapping and the header, in the order the constructor makes them.
  write_imu_log(example_log(Signal::kRate), dir_ / "ok.bin", LogFormat::kBinary);
  std::string bytes;
  {
    std::ifstream in(dir_ / "ok.bin", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto error_of = [&](const std::string& name, const std::string& content) {
    if (!content.empty() || name == "empty.bin") std::ofstream(dir_ / name, std::ios::binary) << content;
    try {
      const MappedBinaryLog m(dir_ / name);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto with = [&](std::size_t at, const std::string& part) {
    return std::string(bytes).replace(at, part.size(), part);
  };
  EXPECT_EQ(error_of("missing.bin", ""), (dir_ / "missing.bin").string() + ": cannot open for reading");
  EXPECT_THAT(error_of("short.bin", bytes.substr(0, 63)),
              testing::HasSubstr("shorter than its 64-byte header (truncated?)"));
  EXPECT_THAT(error_of("magic.bin", with(0, "INSWBLOX")), testing::HasSubstr("not an inswb binary log (bad magic)"));
  EXPECT_THAT(error_of("version.bin", with(8, std::string("\x02\0\0\0", 4))),
              testing::HasSubstr("binary log version 2 is not supported"));
  EXPECT_THAT(error_of("mask.bin", with(12, std::string("\x40\0\0\0", 4))),
              testing::HasSubstr("binary header: bad channel mask or signal code"));
  EXPECT_THAT(error_of("signal.bin", with(16, "\x03")),
              testing::HasSubstr("binary header: bad channel mask or signal code"));
  EXPECT_THAT(error_of("cut.bin", bytes.substr(0, bytes.size() - 8)),
              testing::HasSubstr("binary log should hold " + std::to_string(bytes.size()) + " bytes but has " +
                                 std::to_string(bytes.size() - 8) + " (truncated)"));
  EXPECT_THAT(error_of("long.bin", bytes + "12345678"),
              testing::EndsWith("should hold " + std::to_string(bytes.size()) + " bytes but has " +
                                std::to_string(bytes.size() + 8)));
  EXPECT_EQ(error_of("ok.bin", ""), "no error");
}

TEST_F(Writers, AFailedWriteLeavesNothingBehind) {
  ImuLog empty;
  EXPECT_THROW(write_imu_log(empty, dir_ / "e.csv", LogFormat::kCsv), std::invalid_argument);
  ImuLog no_accel = example_log(Signal::kRate);
  no_accel[Channel::kAx].clear();
  EXPECT_THROW(write_imu_log(no_accel, dir_ / "e.txt", LogFormat::kKfGins), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
  EXPECT_THROW(write_imu_log(example_log(Signal::kRate), dir_ / "no/such/dir/x.csv", LogFormat::kCsv), InputError);
}

}  // namespace
}  // namespace inswb
