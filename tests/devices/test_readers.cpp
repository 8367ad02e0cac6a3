// Every reader on good files and on broken ones: the message names file, line, column, reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/units.hpp>

#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;
using testsupport::temp_dir;
using testsupport::write_text;

class Readers : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = temp_dir("readers");
  std::filesystem::path file(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    write_text(p, text);
    return p;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

std::string error_of(const std::filesystem::path& p, const ReadOptions& o = {}) {
  return testsupport::read_error(p, o);
}

TEST_F(Readers, CsvWithUnitsInTheHeaderAnyOrderAndExtraColumns) {
  const auto p = file("a.csv",
                      "# comment\n"
                      "ax[g],t,gz[deg/s],note,gx[deg/s],gy[deg/s],ay[g],az[g]\n"
                      "0.0,100.000000001,90,hello,0,-180,0,-1\n"
                      "0.5,100.01,90,x,0,-180,0,-1\r\n");
  const ImuLog log = read_imu_log(p, {});
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.t_ns[0], 100'000'000'001LL);  // nanoseconds survive a large epoch
  EXPECT_EQ(log.t_ns[1], 100'010'000'000LL);
  EXPECT_NEAR(log[Channel::kGz][0], units::kPi / 2.0, 1e-15);
  EXPECT_NEAR(log[Channel::kGy][1], -units::kPi, 1e-15);
  EXPECT_NEAR(log[Channel::kAx][1], 0.5 * units::kStandardGravity, 1e-15);
  EXPECT_NEAR(log[Channel::kAz][0], -units::kStandardGravity, 1e-15);
  EXPECT_EQ(log.gyro_signal, Signal::kRate);
}

TEST_F(Readers, CsvDefaultsToSiAndAcceptsASubset) {
  const auto p = file("b.csv", "t,gz\n0,0.1\n0.01,0.2\n0.02,0.3\n");
  const ImuLog log = read_imu_log(p, {});
  EXPECT_TRUE(log.has(Channel::kGz));
  EXPECT_FALSE(log.has(Channel::kGx));
  EXPECT_FALSE(log.has_accel());
  EXPECT_DOUBLE_EQ(log[Channel::kGz][2], 0.3);
}

TEST_F(Readers, CsvForeignHeadersThroughAColumnMapAndRate) {
  const auto p = file("imucal.csv",
                      "part,samples,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n"
                      "x_a,1028,-2052.0,-28.0,-73.0,1.0,0.0,-5.0\n"
                      "x_a,1029,-2059.0,-29.0,-77.0,2.0,-3.0,-5.0\n");
  ReadOptions o;
  o.columns = parse_column_spec("ax=acc_x,ay=acc_y,az=acc_z,gx=gyr_x,gy=gyr_y,gz=gyr_z");
  o.rate_hz = 204.8;
  o.gyro_unit = GyroUnit::kCounts;
  o.accel_unit = AccelUnit::kCounts;
  const ImuLog log = read_imu_log(p, o);
  EXPECT_EQ(log.accel_signal, Signal::kCounts);
  EXPECT_DOUBLE_EQ(log[Channel::kAx][1], -2059.0);
  EXPECT_EQ(log.t_ns[1], std::llround(1e9 / 204.8));
}

TEST_F(Readers, ProfileAxisMapIsApplied) {
  const auto p = file("c.csv", "t,gx,gy,gz,ax,ay,az\n0,1,2,3,4,5,6\n1,1,2,3,4,5,6\n");
  ReadOptions o;
  Eigen::Matrix3d rfu_to_frd;
  rfu_to_frd << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  o.C_s_b = rfu_to_frd;
  const ImuSample s = read_imu_log(p, o).sample(0);
  EXPECT_EQ(s.gyro, Eigen::Vector3d(2, 1, -3));
  EXPECT_EQ(s.accel, Eigen::Vector3d(5, 4, -6));
}

TEST_F(Readers, TimeWindowIsRelativeToTheFirstSample) {
  std::string text = "t,gx\n";
  for (int k = 0; k < 100; ++k) text += std::to_string(1000 + k * 0.1) + "," + std::to_string(k) + "\n";
  ReadOptions o;
  o.start_s = 2.0;
  o.end_s = 3.0;
  const ImuLog log = read_imu_log(file("w.csv", text), o);
  ASSERT_EQ(log.size(), 11u);
  EXPECT_DOUBLE_EQ(log[Channel::kGx].front(), 20.0);
}

TEST_F(Readers, CsvTimeIsReadToTheNanosecondInEveryPlainForm) {
  // Hand-computed: nine decimals are exact, the tenth rounds half up, later ones are dropped; a
  // sign, a bare integer, a trailing or leading point are numbers too. The second file has blanks
  // after the commas, which send every row through the general path: the same times.
  const std::string rows[] = {"-0.5", "+2", "3.", "4.1234567895", "5.12345678949", ".25e1", "  6.000000001  "};
  const std::int64_t want[] = {-500'000'000LL,  2'000'000'000LL, 3'000'000'000LL, 4'123'456'790LL,
                               5'123'456'789LL, 2'500'000'000LL, 6'000'000'001LL};
  for (const char* blank : {"", " "}) {
    std::string text = "t,gx\n";
    for (const std::string& t : rows) text += t + "," + blank + "1\n";
    const ImuLog log = read_imu_log_lenient(file("times.csv", text), {}).log;
    ASSERT_EQ(log.size(), std::size(rows));
    for (std::size_t k = 0; k < std::size(rows); ++k)
      EXPECT_EQ(log.t_ns[k], want[k]) << rows[k] << " blank '" << blank << "'";
  }
  // An empty or sign-only time is no time at all (it used to read as 0 s).
  EXPECT_THAT(error_of(file("t1.csv", "t,gx\n0,1\n,1\n")), HasSubstr("t1.csv:3:1: time '' is not a finite number"));
  EXPECT_THAT(error_of(file("t2.csv", "t,gx\n0,1\n-,1\n")), HasSubstr("t2.csv:3:1: time '-' is not a finite number"));
  EXPECT_THAT(error_of(file("t3.csv", "t,gx\n0,1\n . ,1\n")), HasSubstr("t3.csv:3:1: time '.' is not a finite number"));
  EXPECT_THAT(error_of(file("t4.csv", "t,gx\n0,1\n9000000001,1\n")),
              HasSubstr("t4.csv:3:1: time '9000000001' is not a finite number"));
}

TEST_F(Readers, CsvInTheShapesOtherToolsWrite) {
  // One log written as a spreadsheet in a European locale (';' and decimal commas), with tabs
  // (Xsens-style exports, named .txt), with runs of blanks, with every field quoted (pandas'
  // QUOTE_ALL) and with a trailing delimiter: each reads as the plain CSV does, to the bit.
  const std::string plain =
      "t,gx,gy,gz,ax,ay,az\n0.000,0.001,-2.5e-05,0.003,0.01,0.02,-9.81\n0.010,0.0015,2e-5,0.003,0.011,0.02,-9.8075\n";
  const ImuLog want = read_imu_log(file("plain.csv", plain), {});
  ASSERT_EQ(want.size(), 2u);
  auto edit = [&](char delimiter, char decimal, const std::string& around, const std::string& end) {
    std::string out;
    for (std::size_t i = 0; i < plain.size(); ++i) {
      const char c = plain[i];
      const bool field_start = i == 0 || plain[i - 1] == '\n';
      if (field_start && plain.compare(i, 1, "\n") != 0) out += around;
      if (c == ',')
        out += around + delimiter + around;
      else if (c == '.')
        out += decimal;
      else if (c == '\n')
        out += around + end + "\n";
      else
        out += c;
    }
    return out;
  };
  const std::pair<const char*, std::string> shapes[] = {
      {"european.csv", edit(';', ',', "", "")},           {"tabs.txt", edit('\t', '.', "", "")},
      {"tabs_comma.txt", edit('\t', ',', "", "")},        {"blanks.txt", edit(' ', '.', "", "")},
      {"quoted.csv", edit(',', '.', "\"", "")},           {"trailing.csv", edit(',', '.', "", ",")},
      {"quoted_semicolons.csv", edit(';', ',', "\"", "")}};
  for (const auto& [name, text] : shapes) {
    const ImuLog got = read_imu_log(file(name, text), {});
    ASSERT_EQ(got.size(), want.size()) << name << "\n" << text;
    EXPECT_EQ(got.t_ns, want.t_ns) << name;
    for (int c = 0; c < kChannelCount; ++c) EXPECT_EQ(got.channel[c], want.channel[c]) << name << " channel " << c;
  }
  // Lines ended by CR alone (classic Mac OS, some serial loggers), in a file short enough for one
  // 64 KiB line and in one that is not: the same samples, the same line numbers in errors.
  std::string cr = plain;
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  const ImuLog got_cr = read_imu_log(file("cr.csv", cr), {});
  EXPECT_EQ(got_cr.t_ns, want.t_ns);
  EXPECT_EQ(got_cr[Channel::kGy], want[Channel::kGy]);
  std::string long_cr = "t,gx\r";
  for (int k = 0; k < 20000; ++k) long_cr += std::to_string(k) + ".5,0.25\r";
  EXPECT_EQ(read_imu_log(file("long_cr.csv", long_cr), {}).size(), 20000u);
  EXPECT_THAT(error_of(file("bad_cr.csv", "t,gx\r0,1\r0.1,x\r")),
              HasSubstr("bad_cr.csv:3:5: column 'gx': 'x' is not a number"));
  // Runs of blanks, leading ones and a blank before the newline take the general path.
  const ImuLog ragged = read_imu_log(file("ragged.txt",
                                          "t gx gy gz ax ay az\n  0.000   0.001 -2.5e-05 0.003 0.01 0.02 -9.81 \n"
                                          "0.010 0.0015\t2e-5 0.003 0.011 0.02 -9.8075\n"),
                                     {});
  EXPECT_EQ(ragged.t_ns, want.t_ns);
  EXPECT_EQ(ragged[Channel::kAz], want[Channel::kAz]);
  // A tab inside a field that no channel takes is a field boundary too, as on the general path.
  EXPECT_THAT(error_of(file("skip.txt", "t note gx\n0.1 ab\tc 1\n")),
              HasSubstr("skip.txt:2: expected 3 fields as in the header, found 4"));
  // The look for decimal commas leaves a bad first row to the body's reading, which names file and line.
  EXPECT_THAT(error_of(file("nul.csv", "t;gx\n0,0;1" + std::string(1, '\0') + ",5\n"),
                       [] {
                         ReadOptions o;
                         o.format = LogFormat::kCsv;
                         return o;
                       }()),
              HasSubstr("nul.csv:2:6: NUL byte"));
  EXPECT_THAT(error_of(file("long.csv", "t;gx\n" + std::string(70000, '0') + ";1\n")),
              HasSubstr("long.csv:2: line longer than"));
  // The other separator than the first data row's is named, not misread.
  EXPECT_THAT(error_of(file("mixed.csv", "t;gx\n0,0;1,5\n0,1;1.5\n")),
              HasSubstr("mixed.csv:3:5: column 'gx': '1.5' is not a number (a decimal point in a file whose first data "
                        "row has decimal commas)"));
  EXPECT_THAT(error_of(file("late.csv", "t;gx\n0;1\n0,1;1,5\n")),
              HasSubstr("late.csv:3:1: time '0,1' is not a finite number (a decimal comma?"));
}

TEST_F(Readers, CsvWithARowOfUnitsUnderTheHeader) {
  // Loggers and spreadsheets that put the units in a second row: read as if they were in the
  // header's brackets (1 deg/s = pi/180 rad/s, 1 g = 9.80665 m/s^2 by definition, 5 ms = 5e6 ns).
  const std::string bracketed = "t[ms],gx[deg/s],note,az[g]\n0,1.5,a,1\n5,-3,b,0.5\n";
  const ImuLog want = read_imu_log(file("bracketed.csv", bracketed), {});
  ASSERT_EQ(want.size(), 2u);
  EXPECT_EQ(want.t_ns, (std::vector<std::int64_t>{0, 5'000'000}));
  EXPECT_DOUBLE_EQ(want[Channel::kGx][0], 1.5 * 3.141592653589793 / 180.0);
  EXPECT_DOUBLE_EQ(want[Channel::kAz][1], 0.5 * 9.80665);
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"row.csv", "t,gx,note,az\nms,deg/s,,g\n0,1.5,a,1\n5,-3,b,0.5\n"},
           {"brackets.csv", "# units in the second row\nt;gx;note;az\n[ms];[deg/s];[-];(g)\n0;1,5;a;1\n5;-3;b;0,5\n"},
           {"blanks.txt", "t gx note az\nms deg/s - g\n0 1.5 a 1\n5 -3 b 0.5\n"},
           {"agreeing.csv", "t[ms],gx,note,az[g]\nms,deg/s,x,g\n0,1.5,a,1\n5,-3,b,0.5\n"}}) {
    const ImuLog got = read_imu_log(file(name, text), {});
    EXPECT_EQ(got.t_ns, want.t_ns) << name;
    EXPECT_EQ(got[Channel::kGx], want[Channel::kGx]) << name;
    EXPECT_EQ(got[Channel::kAz], want[Channel::kAz]) << name;
  }
  // Units in parentheses after the name, as pandas and LabVIEW exports write them; a name that
  // --columns maps whole keeps its parentheses.
  const ImuLog paren = read_imu_log(file("paren.csv", "t (ms),gx(deg/s),note (x),az (g)\n0,1.5,a,1\n5,-3,b,0.5\n"), {});
  EXPECT_EQ(paren.t_ns, want.t_ns);
  EXPECT_EQ(paren[Channel::kGx], want[Channel::kGx]);
  EXPECT_EQ(paren[Channel::kAz], want[Channel::kAz]);
  ReadOptions whole;
  whole.columns = parse_column_spec("t=t,gx=rate(x)");
  const ImuLog kept = read_imu_log(file("whole.csv", "t,rate(x)\n0,1.5\n"), whole);
  EXPECT_EQ(kept[Channel::kGx][0], 1.5);  // rad/s: no unit taken from the name
  // Parentheses that hold no unit of the column's kind are part of the name: an extra column.
  const ImuLog extra = read_imu_log(file("extra.csv", "t,gx,gx (raw),gx (deg/h)x\n0,1.5,7,8\n"), {});
  EXPECT_EQ(extra[Channel::kGx][0], 1.5);
  EXPECT_THAT(error_of(file("paren_bad.csv", "t,gx (furlong/s)\n0,1\n")),
              HasSubstr("header names none of gx,gy,gz,ax,ay,az (it has: t, gx (furlong/s))"));
  // Line numbers count the row of units; its words are checked where they stand.
  EXPECT_THAT(error_of(file("row_bad.csv", "t,gx\ns,deg/s\n0,1\n0.1,x\n")),
              HasSubstr("row_bad.csv:4:5: column 'gx': 'x' is not a number"));
  EXPECT_THAT(error_of(file("row_unit.csv", "t,gx\ns,furlong/s\n0,1\n")), HasSubstr("row_unit.csv:2:3:"));
  EXPECT_THAT(error_of(file("row_time.csv", "t,gx\nh,deg/s\n0,1\n")),
              HasSubstr("row_time.csv:2:1: time unit 'h' is not one of s, ms, us, ns"));
  EXPECT_THAT(error_of(file("row_clash.csv", "t,gx[rad/s]\ns,deg/s\n0,1\n")),
              HasSubstr("row_clash.csv:2:3: the row of units gives 'deg/s' for 'gx', whose header says [rad/s]"));
  ReadOptions deg;
  deg.gyro_unit = GyroUnit::kRadS;
  EXPECT_THAT(error_of(file("row_option.csv", "t,gx\ns,deg/s\n0,1\n"), deg),
              HasSubstr("row_option.csv:2:3: the row of units gives [deg/s] and --gyro-unit says otherwise"));
  // A first data row is not a row of units, with either decimal separator; nor is a row of blanks.
  EXPECT_EQ(read_imu_log(file("commas.csv", "t;gx\n0,5;1,5\n"), {})[Channel::kGx][0], 1.5);
  EXPECT_THAT(error_of(file("empty_row.csv", "t,gx\n,\n0,1\n")), HasSubstr("empty_row.csv:2:1:"));
}

TEST_F(Readers, CsvErrorsNameLineColumnAndReason) {
  EXPECT_THAT(error_of(file("e1.csv", "t,gx,gy\n0,1,2\n0.1,1\n")), HasSubstr("e1.csv:3: expected 3 fields"));
  EXPECT_THAT(error_of(file("e1.csv", "t,gx,gy\n0,1,2\n0.1,1\n")), HasSubstr("truncated"));
  EXPECT_THAT(error_of(file("e2.csv", "t,gx\n0,1\n0.1,abc\n")),
              HasSubstr("e2.csv:3:5: column 'gx': 'abc' is not a number"));
  EXPECT_THAT(error_of(file("e3.csv", "t,gx\n0,1\n0.1,nan\n")), HasSubstr("e3.csv:3:5: value is NaN or infinite"));
  EXPECT_THAT(error_of(file("e4.csv", "t,gx\n0,1\n0.1,inf\n")), HasSubstr("NaN or infinite"));
  EXPECT_THAT(error_of(file("e5.csv", "t,gx\n0,1\n0.2,1\n0.1,1\n")), HasSubstr("e5.csv:4:1: time goes backwards"));
  EXPECT_THAT(error_of(file("e6.csv", "t,gx\n0,1\n0,1\n")), HasSubstr("e6.csv:3:1: duplicated time"));
  EXPECT_THAT(error_of(file("e7.csv", "time,omega\n0,1\n")), HasSubstr("header names none of gx"));
  EXPECT_THAT(error_of(file("e8.csv", "gx,gy\n0,1\n")), HasSubstr("give --rate"));
  EXPECT_THAT(error_of(file("e8b.csv", "Time,GX\n0,1\n")),
              HasSubstr("e8b.csv:1: no time column 't' in the header (it has: Time, GX): map a time column named "
                        "otherwise with --columns t=NAME"));
  EXPECT_THAT(error_of(file("e9.csv", "t,gx[furlongs]\n0,1\n")),
              HasSubstr("e9.csv:1:3: gyro unit 'furlongs' is not one of"));
  EXPECT_THAT(error_of(file("e10.csv", "# only a comment\n")), HasSubstr("no header line"));
  EXPECT_THAT(error_of(file("e11.csv", "t,gx\n")), HasSubstr("holds no samples"));
  EXPECT_THAT(error_of(file("e12.csv", "t,gx,gx\n0,1,1\n")), HasSubstr("twice"));
  EXPECT_THAT(error_of(dir_ / "missing.csv"), HasSubstr("missing.csv: cannot open"));
  ReadOptions o;
  o.gyro_unit = GyroUnit::kRadS;
  EXPECT_THAT(error_of(file("e13.csv", "t,gx[deg/s]\n0,1\n"), o), HasSubstr("--gyro-unit says otherwise"));
  o = {};
  o.columns = parse_column_spec("gx=gyro_x");
  EXPECT_THAT(error_of(file("e14.csv", "t,gyr_x\n0,1\n"), o), HasSubstr("no such column (it has: t, gyr_x)"));
}

TEST_F(Readers, LenientReadReportsEveryAnomaly) {
  const auto r = read_imu_log_lenient(file("l.csv", "t,gx,ax\n0,1,1\n0.1,nan,1\n0.1,1,inf\n0.05,1,1\n"), {});
  ASSERT_EQ(r.anomalies.size(), 4u);
  EXPECT_EQ(r.anomalies[0].kind, LogAnomaly::Kind::kNonFinite);
  EXPECT_EQ(r.anomalies[1].kind, LogAnomaly::Kind::kTimeDuplicated);
  EXPECT_EQ(r.anomalies[3].kind, LogAnomaly::Kind::kTimeNotIncreasing);
  EXPECT_EQ(r.anomalies[3].line, 5);
}

TEST_F(Readers, ColumnsFileWithRateAndUnits) {
  ReadOptions o;
  o.columns = parse_column_spec("ax,ay,az,gx,gy,gz");
  o.rate_hz = 100.0;
  const auto p = file("m.log",
                      "-8.42090 0.06710 5.24511 0.03515 0.00213 0.04155\n"
                      "-8.47839 -0.01432 5.18763 0.03089 0.00107 0.02983\n");
  EXPECT_EQ(guess_format(p, o), LogFormat::kColumns);
  const ImuLog log = read_imu_log(p, o);
  EXPECT_EQ(log.t_ns[1], 10'000'000);
  EXPECT_DOUBLE_EQ(log[Channel::kGz][1], 0.02983);
  o.columns = parse_column_spec("t,_,gx");
  o.rate_hz.reset();
  o.gyro_unit = GyroUnit::kDeg;  // per-sample increments in degrees
  const ImuLog inc = read_imu_log(file("n.txt", "0.0 9 1.0\n0.01 9 2.0\n"), o);
  EXPECT_EQ(inc.gyro_signal, Signal::kIncrement);
  EXPECT_NEAR(inc[Channel::kGx][1], 2.0 * units::kDegToRad, 1e-16);
}

TEST_F(Readers, ColumnsErrors) {
  ReadOptions o;
  EXPECT_THAT(error_of(file("c1.txt", "1 2 3\n"), o), HasSubstr("give --columns"));
  o.format = LogFormat::kColumns;
  EXPECT_THAT(error_of(file("c1.txt", "1 2 3\n"), o), HasSubstr("give --columns"));
  o.columns = parse_column_spec("t,gx,gy");
  EXPECT_THAT(error_of(file("c2.txt", "0 1 2\n1 1\n"), o), HasSubstr("c2.txt:2: expected 3 columns, found 2"));
  EXPECT_THAT(error_of(file("c3.txt", "0 1 2\n1 1 x2\n"), o), HasSubstr("c3.txt:2:5: column 'gy': 'x2'"));
  EXPECT_THROW(parse_column_spec("t,gx,gx"), InputError);
  EXPECT_THROW(parse_column_spec("t,gq"), InputError);
  EXPECT_THROW(parse_column_spec("gx=a,gy"), InputError);
}

TEST_F(Readers, KfGinsIncrements) {
  const auto p = file("k.txt",
                      "# KF-GINS\n456300.005 1e-5 -2e-5 3e-5 0.001 0.002 -0.049\n"
                      "456300.010 1e-5 -2e-5 3e-5 0.001 0.002 -0.049\n");
  EXPECT_EQ(guess_format(p, {}), LogFormat::kKfGins);
  const ImuLog log = read_imu_log(p, {});
  EXPECT_EQ(log.gyro_signal, Signal::kIncrement);
  EXPECT_EQ(log.t_ns[1] - log.t_ns[0], 5'000'000);
  EXPECT_DOUBLE_EQ(log[Channel::kAz][0], -0.049);
  ReadOptions o;
  o.gyro_unit = GyroUnit::kDegS;
  EXPECT_THAT(error_of(p, o), HasSubstr("KF-GINS files hold increments"));
  EXPECT_THAT(error_of(file("k2.txt", "1 1 1 1 1 1 1\n2 1 1 1 1 1\n"), {}),
              HasSubstr("k2.txt:2: expected 7 columns, found 6"));
}

TEST_F(Readers, PsinsSimuText) {
  const auto p = file("s.imu",
                      "% PSINS-format SIMU log file.\n%   comment\n\n"
                      "0.000000 0.000000 -90.600000 0.000000 0.000000 0.000000\n"
                      "34.24604800 108.90966400 380.000 0.00000000 10.00000000 9.780327\n"
                      "0.100000 0.100000 0.100000 125.000 125.000 125.000\n"
                      "0 0 2 0 0 80\n0 0 7 0 2 80\n");
  EXPECT_EQ(guess_format(p, {}), LogFormat::kPsins);
  const ImuLog log = read_imu_log(p, {});
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.t_ns[0], 10'000'000);  // sample k (1-based) at k·ts
  EXPECT_NEAR(log[Channel::kGz][1], 7 * 0.1 * units::kArcsecToRad, 1e-20);
  EXPECT_NEAR(log[Channel::kAz][0], 80 * 125e-6 * 9.780327, 1e-15);
  ASSERT_TRUE(log.site.has_value());
  EXPECT_NEAR(units::rad_to_deg(log.site->lat_rad), 34.246048, 1e-12);
  EXPECT_EQ(log.site->h_m, 380.0);
  EXPECT_THAT(error_of(file("s2.imu", "% x\n1 2 3 4 5 6\n1 2 3 4 5 6\n")), HasSubstr("PSINS header line missing"));
  EXPECT_THAT(error_of(file("s3.imu", "% x\n0 0 0 0 0 0\n34 108 380 0 10 9.78\n0.1 0.1 0.1 125 125 125\n1 2 3 4 5\n")),
              HasSubstr("s3.imu:5: expected 6 integer increments"));
  EXPECT_THAT(
      error_of(file("s4.imu", "% x\n0 0 0 0 0 0\n34 108 380 0 10 9.78\n0.1 0.1 0.1 125 125 125\n1 2 3 4 5 6.5\n")),
      HasSubstr("s4.imu:5:11: '6.5' is not an integer count"));
}

TEST_F(Readers, UnitWords) {
  EXPECT_EQ(parse_gyro_unit("deg/h"), GyroUnit::kDegH);
  EXPECT_EQ(parse_accel_unit("m/s^2"), AccelUnit::kMps2);
  EXPECT_EQ(parse_log_format("bin"), LogFormat::kBinary);
  EXPECT_THROW(parse_gyro_unit("dps"), InputError);
  EXPECT_THROW(parse_accel_unit("G"), InputError);
  EXPECT_THAT(
      [] {
        try {
          parse_log_format("xls");
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("csv, columns, kfgins, psins, bin"));
}

TEST(RealData, EveryImuLogInSharedDataParses) {
  INSWB_SHARED_DATA_OR_SKIP(psins, "align/psins_lasergyro.imu");
  const ImuLog laser = read_imu_log(psins, {});
  EXPECT_EQ(laser.size(), 184718u);  // README: 184 718 samples
  EXPECT_NEAR(units::ns_to_s(laser.t_ns.back()), 1847.18, 1e-9);
  ReadOptions xs;
  xs.columns = parse_column_spec("t,ax,ay,az");
  xs.accel_unit = AccelUnit::kCounts;
  const ImuLog acc = read_imu_log(testsupport::shared_data_dir() / "calib/imu_tk_xsens/xsens_acc.mat", xs);
  EXPECT_EQ(acc.size(), 51175u);
  EXPECT_NEAR(units::ns_to_s(acc.t_ns.front()), 0.02984, 1e-12);
  ReadOptions mk;
  mk.columns = parse_column_spec("ax,ay,az,gx,gy,gz");
  mk.rate_hz = 100.0;
  for (int i = 0; i < 5; ++i) {
    const ImuLog m =
        read_imu_log(testsupport::shared_data_dir() / ("calib/mikoff_mpu9150/imu" + std::to_string(i) + ".log"), mk);
    EXPECT_GT(m.size(), 15900u);
  }
  ReadOptions fer;
  fer.columns = parse_column_spec("gx=gyr_x,gy=gyr_y,gz=gyr_z,ax=acc_x,ay=acc_y,az=acc_z");
  fer.rate_hz = 102.4;
  fer.gyro_unit = GyroUnit::kDegS;
  const ImuLog f = read_imu_log(testsupport::shared_data_dir() / "calib/imucal/example_ferraris_session.csv", fer);
  EXPECT_EQ(f.size(), 10376u);
}

}  // namespace
}  // namespace inswb
