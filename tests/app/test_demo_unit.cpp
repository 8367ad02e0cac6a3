// The demo's report as its reader sees page 1 (issue 28's bar): the unit named, every stage with a
// verdict, no SHA-256; the demo unit quieter than its spec sheet passes, and a unit exactly at
// the sheet's limits cannot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <inswb/app/exit_codes.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::slurp;
using testsupport::source_dir;
using testsupport::write_text;

// What `pdftotext` reads off one page (poppler-utils, installed by setup.sh).
std::string page_text(const std::filesystem::path& pdf, int page) {
  const std::string cmd = "pdftotext -layout -f " + std::to_string(page) + " -l " + std::to_string(page) + " '" +
                          pdf.string() + "' - 2>/dev/null";
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

TEST(DemoUnit, PageOneIsTheVerdictWithoutHashes) {
  ::unsetenv("DISPLAY");
  const auto dir = testsupport::temp_dir("demo_unit");
  const CliRun demo = inswb({"demo", "-o", dir.string(), "--no-db"});
  ASSERT_EQ(demo.code, kExitOk) << demo.err;
  const std::string p1 = page_text(dir / "report.pdf", 1);
  ASSERT_FALSE(p1.empty()) << "pdftotext read nothing";
  EXPECT_THAT(p1, HasSubstr("DEMO-001"));
  EXPECT_THAT(p1, HasSubstr("IMU500 (simulated)"));
  EXPECT_THAT(p1, HasSubstr("latitude 23.0293°"));
  // Every stage of the session on its own line with one of the verdict words.
  for (const char* stage : {"accelerometer calibration", "gyro calibration", "Allan characterization", "log inspection",
                            "static alignment"}) {
    const std::regex line(std::string(stage) + R"( +(PASS|MARGINAL|FAIL|not run|not judged) )");
    EXPECT_TRUE(std::regex_search(p1, line)) << stage << " has no verdict on page 1:\n" << p1;
  }
  // 70 % of the sheet with an hour of data: every upper bound is far inside the limit.
  EXPECT_TRUE(std::regex_search(p1, std::regex("Allan characterization +PASS"))) << p1;
  EXPECT_FALSE(std::regex_search(p1, std::regex("[0-9a-f]{64}"))) << "a SHA-256 on page 1";
  // The hashes are in the appendix, as a table.
  const std::string noise_sha =
      nlohmann::json::parse(slurp(dir / "manifest.json"))["stages"]["allan"]["outputs"]["noise.json"]
          .get<std::string>();
  std::string all;
  for (int p = 2; p < 40; ++p) all += page_text(dir / "report.pdf", p);
  EXPECT_THAT(all, HasSubstr("Appendix A: provenance"));
  EXPECT_THAT(all, HasSubstr(noise_sha));
  EXPECT_THAT(all, HasSubstr("Appendix B: resolved options"));
  std::filesystem::remove_all(dir);
}

// A stage that failed in the latest run keeps its earlier results in the folder (the session
// restores them): page 1 must not read them as this run's.
TEST(DemoUnit, AStageThatFailedThisRunIsAFailOnPageOneWhateverItsOldFileSays) {
  ::unsetenv("DISPLAY");
  const auto dir = testsupport::temp_dir("failed_stage");
  std::string sc = slurp(source_dir() / "datasets/demo/allan_static.yaml");
  sc = std::regex_replace(sc, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
  sc = std::regex_replace(sc, std::regex("duration_s: 3600"), "duration_s: 600");
  write_text(dir / "static.yaml", sc);
  const auto session = [&](const std::string& log) {
    write_text(dir / "s.yaml",
               "schema_version: 1\nunit: {serial: FAIL-1, name: failing unit, profile: " +
                   (source_dir() / "devices/profiles/imu500.yaml").string() +
                   "}\nsite: {lat_deg: 23.0293, height_m: 30}\ndate: 2026-12-01\nstages:\n  allan: {log: " + log +
                   "}\n  export: [{to: vins}]\n");
    return inswb({"run", (dir / "s.yaml").string(), "-o", (dir / "out").string(), "--no-db"});
  };
  ASSERT_EQ(session("{scenario: static.yaml}").code, kExitOk);
  EXPECT_THAT(page_text(dir / "out/report.pdf", 1), HasSubstr("2026-12-01 (the session's date)"));
  const CliRun r = session((dir / "gone.bin").string());  // its input is missing: the stage fails
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.out, HasSubstr("export: not run: the allan stage failed"));
  const std::string p1 = page_text(dir / "out/report.pdf", 1);
  EXPECT_TRUE(std::regex_search(p1, std::regex("Allan characterization +FAIL"))) << p1;
  EXPECT_THAT(p1, HasSubstr("earlier run"));
  EXPECT_THAT(p1, HasSubstr("export: not run in the session's latest run (its allan stage failed)"));
  std::filesystem::remove_all(dir);
}

// The demo's Allan scenario without its quieter noise: the unit exactly at the IMU500's sheet.
TEST(DemoUnit, AUnitAtTheLimitOfItsSheetIsNeverAPass) {
  const auto dir = testsupport::temp_dir("limit_unit");
  std::string sc = slurp(source_dir() / "datasets/demo/allan_static.yaml");
  const auto cut = sc.find("\nnoise:");
  ASSERT_NE(cut, std::string::npos);
  sc = sc.substr(0, cut + 1);
  const std::string profile = (source_dir() / "devices/profiles/imu500.yaml").string();
  sc.replace(sc.find("../../devices/profiles/imu500.yaml"), 34, profile);
  write_text(dir / "limit.yaml", sc);
  ASSERT_EQ(inswb({"simulate", (dir / "limit.yaml").string(), "-o", (dir / "sim").string()}).code, kExitOk);
  const CliRun r =
      inswb({"allan", (dir / "sim/allan_static.bin").string(), "--profile", profile, "-o", (dir / "a").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto noise = nlohmann::json::parse(slurp(dir / "a/noise.json"));
  int pass = 0, marginal = 0;
  for (const auto& line : noise["spec_check"]) {
    pass += line["verdict"] == "PASS";
    marginal += line["verdict"] == "MARGINAL";
  }
  // The truth sits on each limit: a PASS needs the 68 % upper bound below it (a 16 % chance per
  // line), so twelve lines are never all PASS, and the truth inside the bounds (68 %) is a MARGINAL.
  EXPECT_LT(pass, 6) << noise["spec_check"].dump();
  EXPECT_GE(marginal, 4) << noise["spec_check"].dump();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::app
