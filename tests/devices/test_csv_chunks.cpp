// A long CSV is parsed in chunks on several threads (devices/src/formats/csv_body.cpp): what it gives must
// be what one pass gives, sample for sample, anomaly for anomaly, error for error, with the line
// numbers of the file. The logs here are 16 MB, four times the 4 MB per chunk that splits a body.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/memory.hpp>
#include <string>

#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;

constexpr int kRows = 150'000;  // ≈ 16 MB

// Row k of the test log: time k/600 s, values that tell the row and the column apart.
std::string row(int k, char sep = ',') {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.9f%c%.17g%c%.17g%c%.17g%c%.17g%c%.17g%c%.17g", k / 600.0, sep, 1e-5 * k, sep,
                -2e-5 * k, sep, 3e-7 * k, sep, 0.01 + 1e-9 * k, sep, -0.02, sep, -9.8 - 1e-8 * k);
  return buf;
}

// The log's text; `edit(k, line)` may change row k's line (row k is line k + 2: the header is line 1).
std::string log_text(const std::function<void(int, std::string&)>& edit = {}, const std::string& eol = "\n") {
  std::string text = "t,gx,gy,gz,ax,ay,az" + eol;
  text.reserve(static_cast<std::size_t>(kRows) * 140);
  for (int k = 0; k < kRows; ++k) {
    std::string line = row(k);
    if (edit) edit(k, line);
    text += line + eol;
  }
  return text;
}

class CsvChunks : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = testsupport::temp_dir("csv_chunks");
  std::filesystem::path file(const std::string& name, const std::string& text) {
    testsupport::write_text(dir_ / name, text);
    return dir_ / name;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

// The joint of the chunks: a later chunk's samples appended a huge page at a time, each piece of
// the source given back as soon as it is copied; every value arrives, in order, whatever the
// source's alignment against the 2 MB pages (two sizes of element, sources of 0 to 12 pieces).
TEST(AppendReleasing, EveryValueArrivesInOrderAndTheSourceIsLeftEmpty) {
  for (const std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{262'143}, std::size_t{262'145}, std::size_t{3'000'001}}) {
    std::vector<double> into(1000, -1.0), from(n);
    for (std::size_t k = 0; k < n; ++k) from[k] = 0.5 * static_cast<double>(k);
    append_releasing(into, from);
    ASSERT_EQ(into.size(), 1000 + n);
    EXPECT_TRUE(from.empty());
    EXPECT_EQ(into[999], -1.0);
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(into[1000 + k], 0.5 * static_cast<double>(k)) << k << " of " << n;
  }
  std::vector<std::int32_t> into32, from32(1'500'007);
  for (std::size_t k = 0; k < from32.size(); ++k) from32[k] = static_cast<std::int32_t>(k);
  append_releasing(into32, from32);
  ASSERT_EQ(into32.size(), 1'500'007u);
  for (std::size_t k = 0; k < into32.size(); ++k) ASSERT_EQ(into32[k], static_cast<std::int32_t>(k));
}

TEST_F(CsvChunks, EverySampleIsReadInOrder) {
  for (const std::string eol : {"\n", "\r\n"}) {
    const ImuLog log = read_imu_log(file("plain.csv", log_text({}, eol)), {});
    ASSERT_EQ(log.size(), static_cast<std::size_t>(kRows));
    for (int k = 0; k < kRows; k += 997) {
      double t = 0, gx = 0;
      std::sscanf(row(k).c_str(), "%lf,%lf", &t, &gx);
      ASSERT_EQ(log.t_ns[k],
                static_cast<std::int64_t>(std::llround(std::stod(row(k).substr(0, row(k).find(','))) * 1e9)))
          << k;
      ASSERT_EQ(log[Channel::kGx][k], gx) << k;  // correctly rounded, as the text's one pass gives it
      ASSERT_EQ(log[Channel::kAz][k], -9.8 - 1e-8 * k) << k;
    }
    EXPECT_EQ(log[Channel::kAz].back(), -9.8 - 1e-8 * (kRows - 1));
  }
}

TEST_F(CsvChunks, AnErrorLateInTheFileNamesItsLineAndColumn) {
  const int bad = kRows * 4 / 5;
  const auto p = file("late.csv", log_text([&](int k, std::string& line) {
                        if (k == bad) line.replace(line.find(',', line.find(',') + 1) + 1, 4, "x.yz");  // gy
                      }));
  const std::string e = testsupport::read_error(p);
  EXPECT_THAT(e, HasSubstr("late.csv:" + std::to_string(bad + 2) + ":")) << e;
  EXPECT_THAT(e, HasSubstr("column 'gy'")) << e;
}

TEST_F(CsvChunks, TheFirstErrorInTheFileIsTheOneReported) {
  const int early = kRows / 5, late = kRows * 4 / 5;
  const auto p = file("two.csv", log_text([&](int k, std::string& line) {
                        if (k == early) line += ",1";              // a field too many
                        if (k == late) line = line.substr(0, 20);  // cut short
                      }));
  const std::string e = testsupport::read_error(p);
  EXPECT_THAT(e, HasSubstr("two.csv:" + std::to_string(early + 2) + ": expected 7 fields")) << e;
}

TEST_F(CsvChunks, CommentsAndBlankLinesKeepTheLineNumbers) {
  const int bad = kRows * 3 / 4;
  const auto p = file("comments.csv", log_text([&](int k, std::string& line) {
                        if (k % 1000 == 500) line = "# a comment\n\n  \n" + line;  // three more lines before this row
                        if (k == bad) line += "junk";
                      }));
  const int extra = 3 * (bad / 1000 + (bad % 1000 >= 500 ? 1 : 0));
  const std::string e = testsupport::read_error(p);
  EXPECT_THAT(e, HasSubstr("comments.csv:" + std::to_string(bad + 2 + extra) + ":")) << e;
}

TEST_F(CsvChunks, TimeAnomaliesAreTheOnesOnePassFinds) {
  // Times repeat or step back around the middle (where the body is cut) and elsewhere. A first row
  // with a blank before a number is read in one pass (the chunked path needs a plain first row):
  // that reading is the reference.
  // The row where two threads cut the body: the first after its middle byte.
  const std::string plain = log_text();
  const std::size_t body = plain.find('\n') + 1;
  const int cut =
      static_cast<int>(std::count(plain.begin() + static_cast<std::ptrdiff_t>(body),
                                  plain.begin() + static_cast<std::ptrdiff_t>(body + (plain.size() - body) / 2), '\n'));
  auto edits = [cut](bool one_pass) {
    return [one_pass, cut](int k, std::string& line) {
      auto time_of = [](int j) {
        const std::string r = row(j);
        return r.substr(0, r.find(','));
      };
      if (one_pass && k == 0) line.insert(line.find(',') + 1, " ");
      if (k > cut - 300 && k < cut + 300)
        line = time_of(cut - 300) + line.substr(line.find(','));  // 599 duplicates, the cut among them
      if (k == 1000 || k == kRows - 10) line = time_of(k - 10) + line.substr(line.find(','));  // steps back
      if (k == kRows / 3) line.replace(line.rfind(',') + 1, std::string::npos, "nan");
    };
  };
  const ReadResult chunked = read_imu_log_lenient(file("chunked.csv", log_text(edits(false))), {});
  const ReadResult one_pass = read_imu_log_lenient(file("one.csv", log_text(edits(true))), {});
  ASSERT_EQ(chunked.log.size(), one_pass.log.size());
  ASSERT_EQ(chunked.anomalies.size(), one_pass.anomalies.size());
  ASSERT_EQ(chunked.anomalies.size(), 599u + 2u + 1u);
  for (std::size_t i = 0; i < chunked.anomalies.size(); ++i) {
    const LogAnomaly &a = chunked.anomalies[i], &b = one_pass.anomalies[i];
    EXPECT_EQ(a.kind, b.kind) << i;
    EXPECT_EQ(a.index, b.index) << i;
    EXPECT_EQ(a.line, b.line) << i;
    EXPECT_EQ(a.column, b.column) << i;
    EXPECT_EQ(a.t_ns, b.t_ns) << i;
    EXPECT_EQ(a.previous_t_ns, b.previous_t_ns) << i;
  }
  EXPECT_EQ(chunked.log.t_ns, one_pass.log.t_ns);
}

TEST_F(CsvChunks, AWindowsEdgeIsInvisible) {
  // Each chunk is read in 256 KB windows cut after their last newline: the rows on both sides of
  // the first chunk's first edge are read like any other, and an error on either names its line.
  const std::string plain = log_text();
  const std::size_t body = plain.find('\n') + 1;
  const std::size_t last_newline = plain.rfind('\n', body + (std::size_t{256} << 10) - 1);
  const int first_of_next =
      static_cast<int>(std::count(plain.begin() + static_cast<std::ptrdiff_t>(body),
                                  plain.begin() + static_cast<std::ptrdiff_t>(last_newline) + 1, '\n'));
  ASSERT_GT(first_of_next, 1000);
  ASSERT_LT(first_of_next, kRows / 2) << "the edge must lie inside the first chunk";
  const ImuLog log = read_imu_log(file("edge.csv", plain), {});
  for (int k : {first_of_next - 1, first_of_next}) {
    double gx = 0;
    std::sscanf(row(k).c_str(), "%*f,%lf", &gx);
    EXPECT_EQ(log[Channel::kGx][static_cast<std::size_t>(k)], gx) << k;
  }
  for (int bad : {first_of_next - 1, first_of_next}) {
    const auto p = file("edge_bad.csv", log_text([&](int k, std::string& line) {
                          if (k == bad) line += ",1";  // a field too many
                        }));
    const std::string e = testsupport::read_error(p);
    EXPECT_THAT(e, HasSubstr("edge_bad.csv:" + std::to_string(bad + 2) + ": expected 7 fields")) << e;
  }
}

TEST_F(CsvChunks, RowsThatAreNotPlainReadTheSame) {
  // Blanks after the commas and a '+' sign: every row takes the general path, with the same values.
  const ImuLog plain = read_imu_log(file("plain.csv", log_text()), {});
  const ImuLog spaced =
      read_imu_log(file("spaced.csv", log_text([](int k, std::string& line) {
                          for (std::size_t i = line.find(','); i != std::string::npos; i = line.find(',', i + 2))
                            line.insert(i + 1, " ");
                          if (k % 2) line.insert(line.find(',') + 2, "+");
                        })),
                   {});
  EXPECT_EQ(plain.t_ns, spaced.t_ns);
  EXPECT_EQ(plain[Channel::kGx], spaced[Channel::kGx]);
  EXPECT_EQ(plain[Channel::kAz], spaced[Channel::kAz]);
}

TEST_F(CsvChunks, SemicolonsAndARateWithoutTimeColumn) {
  std::string text = "gx;gy;gz;ax;ay;az\n";
  for (int k = 0; k < kRows; ++k) text += row(k, ';').substr(row(k, ';').find(';') + 1) + "\n";
  ReadOptions o;
  o.rate_hz = 600.0;
  const ImuLog log = read_imu_log(file("rate.csv", text), o);
  ASSERT_EQ(log.size(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(log.t_ns[kRows - 1], sample_time_ns(kRows - 1, 600.0));
  EXPECT_EQ(log[Channel::kGx][kRows - 1], 1e-5 * (kRows - 1));
}

}  // namespace
}  // namespace inswb
