// The result files' schemas, pinned: each file a session writes (the two calibrations, noise.json,
// alignment.json) and the unit-history document, reduced to its keys and value types, against the
// golden files in tests/golden/. A key renamed, removed or added on one side only fails here, with
// the difference, before the readers in app/results or the report module (which reads the files
// by key, by design) meet it. Each typed reader is checked to give back what its writer wrote.
//
// After an intended schema change: INSWB_UPDATE_GOLDEN=1 build/tests/test_app
// --gtest_filter='ResultFiles.*', then review the diff of tests/golden/ like code.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <inswb/app/align_output.hpp>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/history_json.hpp>
#include <inswb/app/noise_io.hpp>
#include <inswb/devices/units.hpp>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "cli_runner.hpp"
#include "shared_data.hpp"

namespace inswb::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testsupport::slurp;
using testsupport::source_dir;
using testsupport::write_text;

// "path type" per line, sorted: objects by key, the elements of an array merged under "[]",
// integers and reals both "number" (the schema, not the value, is pinned).
void schema_of(const json& j, const std::string& path, std::set<std::string>& out) {
  switch (j.type()) {
    case json::value_t::object:
      out.insert(path + " object");
      for (const auto& [k, v] : j.items())  // a key that is a file path is data (where the test ran)
        schema_of(v, path + "/" + (k.rfind('/', 0) == 0 ? std::string("<path>") : k), out);
      return;
    case json::value_t::array:
      out.insert(path + " array");
      for (const auto& v : j) schema_of(v, path + "/[]", out);
      return;
    case json::value_t::string:
      out.insert(path + " string");
      return;
    case json::value_t::boolean:
      out.insert(path + " boolean");
      return;
    case json::value_t::null:
      out.insert(path + " null");
      return;
    default:
      out.insert(path + " number");
      return;
  }
}

std::string schema_text(const json& j) {
  std::set<std::string> lines;
  schema_of(j, "", lines);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

void expect_golden(const json& j, const std::string& name) {
  const fs::path golden = source_dir() / "tests/golden" / (name + ".schema");
  const std::string now = schema_text(j);
  if (const char* update = std::getenv("INSWB_UPDATE_GOLDEN"); update && *update) {
    write_text(golden, now);
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing (INSWB_UPDATE_GOLDEN=1 writes it)";
  const std::string want = slurp(golden);
  if (now == want) return;
  std::set<std::string> a, b;
  std::istringstream sa(want), sb(now);
  for (std::string l; std::getline(sa, l);) a.insert(l);
  for (std::string l; std::getline(sb, l);) b.insert(l);
  std::string diff;
  for (const auto& l : a)
    if (!b.count(l)) diff += "  - " + l + "\n";
  for (const auto& l : b)
    if (!a.count(l)) diff += "  + " + l + "\n";
  ADD_FAILURE() << name << " no longer has the schema of " << golden << " (- golden, + written):\n" << diff;
}

// One session of the demo unit without its report (the calibrations, Allan on the alignment's
// static log to keep it short, the alignment), and the unit's history of it.
class ResultFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testsupport::temp_dir("result_files"));
    const fs::path demo = source_dir() / "datasets/demo";
    for (const char* f : {"accel_12pos.yaml", "gyro_run_z.yaml", "gyro_run_x.yaml", "gyro_run_y.yaml",
                          "imu500_static.yaml", "evo20m_plan.yaml"}) {
      std::string s = slurp(demo / f);  // the scenarios name their profile relative to datasets/demo
      s = std::regex_replace(s, std::regex("\\.\\./\\.\\./devices/"), (source_dir() / "devices").string() + "/");
      write_text(*dir_ / f, s);
    }
    write_text(*dir_ / "reference.csv", "t,roll,pitch,yaw\n0,1.5,-0.8,75\n");
    write_text(*dir_ / "session.yaml",
               "schema_version: 1\n"
               "unit: {serial: SN-G, name: golden unit, profile: " +
                   (source_dir() / "devices/profiles/imu500.yaml").string() +
                   "}\n"
                   "site: {lat_deg: 23.0293, lon_deg: 120.2203, height_m: 30}\n"
                   "date: 2026-12-24\n"
                   "stages:\n"
                   "  accel: {log: {scenario: accel_12pos.yaml}}\n"
                   "  gyro: {plan: evo20m_plan.yaml, logs: [{scenario: gyro_run_z.yaml}, {scenario: gyro_run_x.yaml}, "
                   "{scenario: gyro_run_y.yaml}]}\n"
                   "  allan: {log: {scenario: imu500_static.yaml}}\n"
                   "  align: {log: {scenario: imu500_static.yaml}, reference: reference.csv}\n"
                   "  report: {enabled: false}\n");
    const std::string db = (*dir_ / "history.sqlite").string();
    run_ = new CliRun(inswb({"run", (*dir_ / "session.yaml").string(), "-o", (*dir_ / "out").string(), "--db", db}));
    history_ = new CliRun(inswb({"history", "SN-G", "--json", "--db", db}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete run_;
    delete history_;
  }
  void SetUp() override {
    ASSERT_EQ(run_->code, kExitOk) << run_->out << run_->err;
    ASSERT_EQ(history_->code, kExitOk) << history_->err;
  }
  static fs::path out(const char* file) { return *dir_ / "out" / file; }

  static fs::path* dir_;
  static CliRun *run_, *history_;
};
fs::path* ResultFiles::dir_ = nullptr;
CliRun* ResultFiles::run_ = nullptr;
CliRun* ResultFiles::history_ = nullptr;

TEST_F(ResultFiles, EachFileKeepsItsSchema) {
  for (const char* f : {"accel_calibration", "gyro_calibration", "noise", "alignment", "inspect"})
    expect_golden(read_json(out((std::string(f) + ".json").c_str())), f);
  expect_golden(json::parse(history_->out), "unit_history");
}

TEST_F(ResultFiles, TheCalibrationReaderGivesBackWhatTheWriterWrote) {
  for (const char* f : {"accel_calibration.json", "gyro_calibration.json"}) {
    const json j = read_json(out(f));
    const TriadCalibration c = load_calibration(out(f));
    EXPECT_EQ(c.counts_input, j["input_unit"] == "counts");
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(c.bias_si()[a], j["bias"][a].get<double>()) << f;  // an SI calibration: no division
      EXPECT_EQ(c.bias_sigma_si()[a], j["sigma"]["bias"][a].get<double>()) << f;
      EXPECT_EQ(c.model.scale_factor[a], j["scale_factor"][a].get<double>()) << f;
    }
  }
}

TEST_F(ResultFiles, TheNoiseReaderGivesBackWhatTheWriterWrote) {
  const json j = read_json(out("noise.json"));
  const NoiseRecord n = load_noise(out("noise.json"));
  ASSERT_EQ(n.axes.size(), j["axes"].size());
  for (const NoiseAxisRecord& a : n.axes)
    for (const auto& [term, t] :
         {std::pair<const char*, const NoiseTermRecord&>{"white", a.white}, {"bias_instability", a.bias_instability}}) {
      const json& w = j["axes"][a.axis]["terms"][term];
      EXPECT_EQ(t.value, w["value"].get<double>()) << a.axis << " " << term;
      EXPECT_EQ(t.lo, w["lo"].get<double>());
      EXPECT_EQ(t.hi, w["hi"].get<double>());
      EXPECT_EQ(t.identifiable, w["identifiable"].get<bool>());
      EXPECT_EQ(t.unit, w["unit"].get<std::string>());
    }
  EXPECT_EQ(n.spec.size(), j.contains("spec_check") ? j["spec_check"].size() : 0u);
  EXPECT_EQ(n.confidence, j["confidence"].get<double>());  // the level of every bound in the file
  for (std::size_t i = 0; i < n.spec.size(); ++i)
    EXPECT_EQ(n.spec[i].confidence, j["spec_check"][i]["confidence"].get<double>());
  // The alignment's reading: six axes, gyro first.
  const align::MeasuredNoise m = load_noise_file(out("noise.json").string());
  ASSERT_EQ(m.axes.size(), 6u);
  EXPECT_EQ(m.axes[0].triad, Triad::kGyro);
  EXPECT_EQ(m.axes[5].triad, Triad::kAccel);
  EXPECT_EQ(m.axes[0].white.value, j["axes"]["gyro_x"]["terms"]["white"]["value"].get<double>());
}

TEST_F(ResultFiles, TheAlignmentReaderGivesBackWhatTheWriterWrote) {
  const json j = read_json(out("alignment.json"));
  const AlignmentRecord r = load_alignment(out("alignment.json"));
  EXPECT_EQ(r.status, j["status"].get<std::string>());
  EXPECT_DOUBLE_EQ(r.roll_rad, units::deg_to_rad(j["roll_deg"].get<double>()));
  EXPECT_DOUBLE_EQ(r.pitch_sigma_rad, units::deg_to_rad(j["sigma_deg"]["pitch"].get<double>()));
  ASSERT_TRUE(r.yaw_rad.has_value());  // the demo's static log at 23° N determines its heading
  EXPECT_DOUBLE_EQ(*r.yaw_rad, units::deg_to_rad(j["yaw_deg"].get<double>()));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(r.gyro_bias_rad_s[a], j["fine"]["gyro_bias"][a].get<double>());
}

TEST_F(ResultFiles, TheUnitHistoryReaderTakesWhatHistoryJsonPrints) {
  const fs::path file = *dir_ / "unit_history.json";
  write_text(file, history_->out);
  const json j = json::parse(history_->out);
  EXPECT_EQ(j["sessions"].size(), 1u);
  // One session: no repeatability is determined, so none is given to the alignment.
  const align::UnitRepeatability u = load_unit_history(file.string());
  EXPECT_EQ(u.gyro_sessions, 0u);
  EXPECT_EQ(u.gyro_bias, 0.0);
}

}  // namespace
}  // namespace inswb::app
