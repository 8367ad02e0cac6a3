// `stages.export` (docs/sessions.md): `inswb run` writes the next tools' files in a stage of their
// own after allan, hashes them in the manifest, reruns only that stage when an export changes, and
// refuses a bad entry at its line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <inswb/app/exit_codes.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testsupport::slurp;
using testsupport::source_dir;
using testsupport::write_text;

class SessionExports : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testsupport::temp_dir("session_exports");
    // Ten minutes of the demo's static unit at 200 Hz: enough for two decades of τ.
    std::string sc = slurp(source_dir() / "datasets/demo/allan_static.yaml");
    sc = std::regex_replace(sc, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
    sc = std::regex_replace(sc, std::regex("duration_s: 3600"), "duration_s: 600");
    write_text(dir_ / "static.yaml", sc);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun run(const std::string& exports) {
    write_text(dir_ / "session.yaml", "schema_version: 1\nunit: {serial: EXP-1, name: export unit, profile: " +
                                          (source_dir() / "devices/profiles/imu500.yaml").string() +
                                          "}\nsite: {lat_deg: 23.0293, height_m: 30}\nstages:\n"
                                          "  allan:\n    log: {scenario: static.yaml}\n  export:\n" +
                                          exports + "  report: {enabled: false}\n");
    return inswb({"run", (dir_ / "session.yaml").string(), "-o", (dir_ / "out").string(), "--no-db"});
  }

  fs::path dir_;
};

TEST_F(SessionExports, WrittenWithTheStageHashedAndRewrittenWhenDeleted) {
  const CliRun r = run("      - {to: openvins}\n      - {to: vins, inflate: 10, file: vins_x10.yaml}\n");
  ASSERT_EQ(r.code, kExitOk) << r.out << r.err;
  const fs::path out = dir_ / "out";
  const std::string ov = slurp(out / "kalibr_imu_chain.yaml");
  EXPECT_THAT(ov, HasSubstr("accelerometer_noise_density:"));
  EXPECT_THAT(slurp(out / "vins_x10.yaml"), HasSubstr("--inflate 10"));
  const auto manifest = nlohmann::json::parse(slurp(out / "manifest.json"));
  const auto& outputs = manifest["stages"]["export"]["outputs"];
  EXPECT_TRUE(outputs.contains("kalibr_imu_chain.yaml")) << outputs.dump();
  EXPECT_TRUE(outputs.contains("vins_x10.yaml")) << outputs.dump();
  // The same densities as imu.yaml, the file the allan stage writes itself (issue 28's bar).
  const std::regex density("gyroscope_noise_density: ([0-9.e+-]+)");
  std::smatch a, b;
  const std::string imu = slurp(out / "imu.yaml");
  ASSERT_TRUE(std::regex_search(imu, a, density));
  ASSERT_TRUE(std::regex_search(ov, b, density));
  EXPECT_DOUBLE_EQ(std::stod(a[1]), std::stod(b[1]));

  fs::remove(out / "vins_x10.yaml");
  const CliRun again = run("      - {to: openvins}\n      - {to: vins, inflate: 10, file: vins_x10.yaml}\n");
  ASSERT_EQ(again.code, kExitOk) << again.err;
  EXPECT_THAT(again.out, HasSubstr("allan: unchanged"));
  EXPECT_THAT(again.out, HasSubstr("export: running"));
  EXPECT_TRUE(fs::exists(out / "vins_x10.yaml"));
  const CliRun third = run("      - {to: openvins}\n      - {to: vins, inflate: 10, file: vins_x10.yaml}\n");
  EXPECT_THAT(third.out, HasSubstr("export: unchanged"));
  // Another inflation reruns the exports alone, never the characterization.
  const CliRun fourth = run("      - {to: openvins}\n      - {to: vins, inflate: 12, file: vins_x10.yaml}\n");
  EXPECT_THAT(fourth.out, HasSubstr("allan: unchanged"));
  EXPECT_THAT(fourth.out, HasSubstr("export: running"));
  EXPECT_THAT(slurp(out / "vins_x10.yaml"), HasSubstr("--inflate 12"));
}

TEST_F(SessionExports, ABadEntryIsRefusedAtItsLine) {
  const struct {
    const char* entry;
    const char* expect;
  } cases[] = {
      {"      - {to: rovio}\n", "session.yaml:8:"},
      {"      - {to: vins, inflate: 0.5}\n", "inflate"},
      {"      - {to: vins, file: ../elsewhere.yaml}\n", "must be a file name inside the results folder"},
      {"      - {to: kalibr, file: noise.json}\n", "a result of the session"},
      {"      - {to: vins}\n      - {to: vins}\n", "two exports write vins_imu.yaml"},
      {"      - {to: vins, colour: red}\n", "unknown key 'stages.export[0].colour'"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.entry);
    EXPECT_EQ(r.code, kExitBadInput) << c.entry << r.out;
    EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.entry;
  }
}

}  // namespace
}  // namespace inswb::app
