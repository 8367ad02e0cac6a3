// Issue 24, the inputs: a time unit the file or --time-unit declares is obeyed, and a check can only
// warn against it, unless the profile's rate refutes it by a power of 1000. 1 Hz logs (NIST's NBS14
// set, averaged outputs) are read as they are declared.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/units.hpp>
#include <string>

#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

// `n` samples of a unit at rest with gravity on z, every `dt` units of time apart, under `header`
// (its first column the time): gx carries a slow ramp so that no channel is stuck.
std::string rest_log(const std::string& header, int n, double dt) {
  std::string text = header + "\n";
  char row[160];
  for (int k = 0; k < n; ++k) {
    std::snprintf(row, sizeof row, "%.17g,%.6g,0,0,0,0,-9.79\n", k * dt, 1e-5 * k / n);
    text += row;
  }
  return text;
}

const Finding& finding(const std::vector<Finding>& findings, const std::string& check) {
  for (const Finding& f : findings)
    if (f.check == check) return f;
  static const Finding none{"", Verdict::kSkipped, "no such finding"};
  return none;
}

DeviceProfile profile_at(double rate_hz) {
  DeviceProfile p;
  p.name = "test";
  p.rate_hz = rate_hz;
  return p;
}

class InputUnits : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testsupport::temp_dir("input_units"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, const std::string& text) {
    testsupport::write_text(dir_ / name, text);
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(InputUnits, TheHeaderDeclaresTheTimeUnitAndTheLogSaysSo) {
  // The same 1 Hz log written in s, ms, us and ns: the same nanoseconds, each unit declared.
  const struct {
    const char* unit;
    double dt;
    TimeUnit declared;
  } kUnits[] = {{"s", 1.0, TimeUnit::kSeconds},
                {"ms", 1e3, TimeUnit::kMilliseconds},
                {"us", 1e6, TimeUnit::kMicroseconds},
                {"ns", 1e9, TimeUnit::kNanoseconds}};
  for (const auto& u : kUnits) {
    const ImuLog log = read_imu_log(file(std::string("t_") + u.unit + ".csv",
                                         rest_log(std::string("t[") + u.unit + "],gx,gy,gz,ax,ay,az", 20, u.dt)),
                                    {});
    ASSERT_EQ(log.size(), 20u) << u.unit;
    EXPECT_EQ(log.t_ns[19] - log.t_ns[0], 19'000'000'000LL) << u.unit;
    ASSERT_TRUE(log.time_unit.has_value()) << u.unit;
    EXPECT_EQ(*log.time_unit, u.declared) << u.unit;
  }
  // No unit: seconds assumed, nothing declared.
  const ImuLog plain = read_imu_log(file("t.csv", rest_log("t,gx,gy,gz,ax,ay,az", 20, 1.0)), {});
  EXPECT_FALSE(plain.time_unit.has_value());
  // A row of units declares it too.
  const ImuLog row = read_imu_log(file("row.csv", "t,gx,gy,gz,ax,ay,az\nms,rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2\n" +
                                                      rest_log("", 5, 1000.0).substr(1)),
                                  {});
  ASSERT_TRUE(row.time_unit.has_value());
  EXPECT_EQ(*row.time_unit, TimeUnit::kMilliseconds);
  EXPECT_EQ(row.t_ns[4] - row.t_ns[0], 4'000'000'000LL);
}

TEST_F(InputUnits, TimeUnitOptionScalesAndMustAgreeWithTheHeader) {
  ReadOptions ms;
  ms.time_unit = parse_time_unit("ms");
  const ImuLog log = read_imu_log(file("plain.csv", rest_log("t,gx,gy,gz,ax,ay,az", 10, 10.0)), ms);
  EXPECT_EQ(log.t_ns[9] - log.t_ns[0], 90'000'000LL);  // 9 intervals of 10 ms
  ASSERT_TRUE(log.time_unit.has_value());
  EXPECT_EQ(*log.time_unit, TimeUnit::kMilliseconds);
  // The same unit twice is fine; a different one is an error at the header's unit.
  EXPECT_EQ(read_imu_log(file("ms.csv", rest_log("t[ms],gx,gy,gz,ax,ay,az", 10, 10.0)), ms).size(), 10u);
  EXPECT_THAT(testsupport::read_error(file("s.csv", rest_log("t[s],gx,gy,gz,ax,ay,az", 10, 1.0)), ms),
              HasSubstr("s.csv:1:1: the header gives the time unit [s] and --time-unit says ms"));
  // A columns file takes it as well; a file without a time column, or of a format with its own
  // time, refuses it.
  ReadOptions columns = ms;
  columns.columns = parse_column_spec("t,gx,gy,gz,ax,ay,az");
  EXPECT_EQ(read_imu_log(file("body.txt", rest_log("", 10, 10.0).substr(1)), columns).t_ns[9], 90'000'000LL);
  ReadOptions timed_by_rate = ms;
  timed_by_rate.rate_hz = 100.0;
  EXPECT_THAT(testsupport::read_error(file("no_t.csv", "gx,gy,gz\n0,0,0\n0,0,0\n"), timed_by_rate),
              HasSubstr("drop --time-unit"));
  ReadOptions kfgins = ms;
  kfgins.format = LogFormat::kKfGins;
  EXPECT_THAT(testsupport::read_error(file("k.txt", "0 0 0 0 0 0 0\n1 0 0 0 0 0 0\n"), kfgins),
              HasSubstr("carries its own time"));
  EXPECT_THROW(parse_time_unit("min"), InputError);
  // --rate beside a time column names the way to declare its unit.
  ReadOptions rate;
  rate.rate_hz = 1.0;
  EXPECT_THAT(testsupport::read_error(file("t1.csv", rest_log("t,gx,gy,gz,ax,ay,az", 10, 1.0)), rate),
              HasSubstr("--time-unit"));
}

TEST_F(InputUnits, ADeclaredUnitOutsideTheImuBandIsAWarningAnUndeclaredOneAFailure) {
  const ImuLog declared = read_imu_log(file("d.csv", rest_log("t[s],gx,gy,gz,ax,ay,az", 600, 1.0)), {});
  const ImuLog undeclared = read_imu_log(file("u.csv", rest_log("t,gx,gy,gz,ax,ay,az", 600, 1.0)), {});
  const InspectOptions o;
  const InspectReport r = inspect(declared, {}, o);
  EXPECT_DOUBLE_EQ(r.rate_hz, 1.0);  // 1 s intervals, exact integer nanoseconds
  EXPECT_EQ(finding(r.findings, "time_units").verdict, Verdict::kWarn) << finding(r.findings, "time_units").message;
  EXPECT_THAT(finding(r.findings, "time_units").message, HasSubstr("declared unit [s]"));
  EXPECT_FALSE(r.has_failures());
  EXPECT_TRUE(unit_check_failures(declared, o).empty());
  const std::vector<Finding> checks = unit_check_findings(declared, o);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_EQ(checks[0].check, "time_units");
  EXPECT_EQ(checks[0].verdict, Verdict::kWarn);
  // Undeclared, the same log is the ms-as-s mix-up it always was.
  const std::vector<Finding> failed = unit_check_failures(undeclared, o);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_THAT(failed[0].message, HasSubstr("milliseconds read as seconds"));
  // --time-unit declares it as the header does.
  InspectOptions by_option;
  by_option.time_unit = TimeUnit::kSeconds;
  EXPECT_EQ(finding(inspect(undeclared, {}, by_option).findings, "time_units").verdict, Verdict::kWarn);
}

TEST_F(InputUnits, AProfilesRateRefutesADeclaredUnitOnlyByAPowerOf1000) {
  // 200 Hz samples in ms under t[s]: 0.2 Hz. The IMU500 profile says 600 Hz: 3000 times faster,
  // which 10^3 explains (the demo's accelerometer session): refused, declared or not.
  const ImuLog ms_as_s = read_imu_log(file("ms.csv", rest_log("t[s],gx,gy,gz,ax,ay,az", 200, 5.0)), {});
  InspectOptions imu500;
  imu500.profile = profile_at(600.0);
  const std::vector<Finding> failed = unit_check_failures(ms_as_s, imu500);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].check, "time_units");
  EXPECT_THAT(failed[0].message, HasSubstr("declared unit [s]"));
  EXPECT_THAT(failed[0].message, HasSubstr("3000 times faster"));
  EXPECT_THAT(failed[0].message, HasSubstr("10^3"));
  EXPECT_THAT(failed[0].message, HasSubstr("milliseconds read as seconds"));
  const ImuLog undeclared = read_imu_log(file("ms_u.csv", rest_log("t,gx,gy,gz,ax,ay,az", 200, 5.0)), {});
  ASSERT_EQ(unit_check_failures(undeclared, imu500).size(), 1u);
  EXPECT_THAT(unit_check_failures(undeclared, imu500)[0].message, HasSubstr("looks like milliseconds read as seconds"));
  // A 1 Hz average of a 200 Hz unit: 200 times slower, which no power of 1000 explains: a warning.
  const ImuLog averaged = read_imu_log(file("avg.csv", rest_log("t[s],gx,gy,gz,ax,ay,az", 300, 1.0)), {});
  InspectOptions slow;
  slow.profile = profile_at(200.0);
  EXPECT_TRUE(unit_check_failures(averaged, slow).empty());
  EXPECT_EQ(finding(unit_check_findings(averaged, slow), "time_units").verdict, Verdict::kWarn);
  // A unit run at 100 Hz of its profile's 600 Hz: a rate set lower, not a unit mix-up.
  const ImuLog slower = read_imu_log(file("100.csv", rest_log("t,gx,gy,gz,ax,ay,az", 300, 0.01)), {});
  EXPECT_TRUE(unit_check_findings(slower, imu500).empty());
}

TEST_F(InputUnits, NistNbs14At1HzIsReadAsDeclared) {
  // NIST SP 1065's 1000-point set, tau0 = 1 s, as a gyro channel in deg/h: the declared 1 Hz is
  // the rate, a warning names it, nothing fails.
  INSWB_SHARED_DATA_OR_SKIP(nbs14, "allan/nbs14_1000pt_freq.txt");
  std::ifstream in(nbs14);
  std::string line, csv = "t[s],gx[deg/h]\n";
  int k = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') csv += std::to_string(k++) + "," + line + "\n";
  ASSERT_EQ(k, 1000);
  const ImuLog log = read_imu_log(file("nbs14.csv", csv), {});
  ASSERT_EQ(log.size(), 1000u);
  EXPECT_EQ(log.t_ns.back() - log.t_ns.front(), 999'000'000'000LL);
  EXPECT_NEAR(log[Channel::kGx][0], units::deg_h_to_rad_s(0.57489047319390363), 1e-22);
  const InspectReport r = inspect(log, {}, {});
  EXPECT_DOUBLE_EQ(r.rate_hz, 1.0);
  EXPECT_FALSE(r.has_failures());
  EXPECT_EQ(finding(r.findings, "time_units").verdict, Verdict::kWarn);
}

// The 100-year sanity check says which way the stamp lies: 4e9 s before the first sample is
// 4e9 / (365 * 86400) = 126.8 years back; -9e18 ns to 9e18 ns is 570.8 years forward.
TEST_F(InputUnits, TheHundredYearCheckKeepsTheSign) {
  const std::string back = testsupport::read_error(file("back.csv", "t,gx\n0,0\n-4e9,0\n"));
  EXPECT_THAT(back,
              HasSubstr("back.csv:3:1: time -4000000000 s lies -126.8 years from the first sample's 0 s (before it"));
  EXPECT_THAT(back, HasSubstr("a corrupted time stamp"));
  const std::string ahead =
      testsupport::read_error(file("ahead.csv", "t[ns],gx\n-9000000000000000000,0\n9000000000000000000,0\n"));
  EXPECT_THAT(ahead, HasSubstr("time 9000000000 s lies +570.8 years from the first sample's -9000000000 s (after it"));
}

}  // namespace
}  // namespace inswb
