// `inswb report` headless: the PDF and one PNG per figure from a full simulated session, with
// DISPLAY unset in this very process; sections whose files are absent are listed; bad input named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <inswb/app/exit_codes.hpp>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using testsupport::slurp;

using ::testing::HasSubstr;
using testsupport::source_dir;
using testsupport::write_text;

TEST(ReportCli, FullSessionWithoutADisplay) {
  ::unsetenv("DISPLAY");
  const auto dir = testsupport::temp_dir("report_cli");
  // The demo session, as `inswb demo` runs it (its report stage renders in-process too).
  const CliRun demo = inswb({"demo", "-o", dir.string(), "--no-db"});
  ASSERT_EQ(demo.code, kExitOk) << demo.err;
  EXPECT_THAT(demo.out, HasSubstr("[6/6] report: done"));
  const CliRun r = inswb({"report", dir.string(), "--serial", "DEMO-001"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const std::string pdf = slurp(dir / "report.pdf");
  ASSERT_GT(pdf.size(), 10000u);
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  for (const char* png :
       {"allan_gyro.png", "allan_accel.png", "calibration_accel_residuals.png", "calibration_gyro_residuals.png",
        "calibration_gyro_plateaus.png", "preprocessing_gx.png", "preprocessing_az.png", "coarse_yaw_window_std.png",
        "coarse_yaw.png", "fine_yaw.png", "dt_histogram.png"}) {
    const std::string bytes = slurp(dir / "figures" / png);
    ASSERT_GT(bytes.size(), 5000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  EXPECT_THAT(r.out, HasSubstr("19 figures"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("left out")));
  std::filesystem::remove_all(dir);
}

TEST(ReportCli, PartialFolderListsWhatIsLeftOutAndBadFoldersAreNamed) {
  ::unsetenv("DISPLAY");
  const auto dir = testsupport::temp_dir("report_partial");
  // Only an accelerometer calibration.
  const auto sim = dir / "sim";
  ASSERT_EQ(inswb({"simulate", (source_dir() / "datasets/demo/accel_12pos.yaml").string(), "-o", sim.string()}).code,
            kExitOk);
  ASSERT_EQ(inswb({"calibrate", "accel", (sim / "accel_12pos.csv").string(), "--lat", "23", "-o", dir.string()}).code,
            kExitOk);
  const CliRun r = inswb({"report", dir.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("left out: Allan characterization (noise.json)"));
  EXPECT_THAT(r.out, HasSubstr("left out: alignment"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.pdf"));
  // An empty folder and a broken result file.
  const auto empty = dir / "empty";
  std::filesystem::create_directories(empty);
  const CliRun e = inswb({"report", empty.string()});
  EXPECT_EQ(e.code, kExitBadInput);
  EXPECT_THAT(e.err, HasSubstr("no result file"));
  write_text(empty / "noise.json", "{ not json");
  const CliRun b = inswb({"report", empty.string()});
  EXPECT_EQ(b.code, kExitBadInput);
  EXPECT_THAT(b.err, HasSubstr("noise.json: not valid JSON"));
  EXPECT_FALSE(std::filesystem::exists(empty / "report.pdf"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app
