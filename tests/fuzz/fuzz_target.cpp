// One libFuzzer target per reader and loader (issue "Foreign data" §6), chosen at compile time by
// INSWB_FUZZ_TARGET. Every input is written to a file, since the readers take paths as users give
// them; an input may make a reader throw the project's error types and nothing else: any other
// exception, a crash or a sanitizer report is a finding (and becomes a test in tests/).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/config_yaml.hpp>
#include <inswb/app/history_json.hpp>
#include <inswb/app/noise_io.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/reference_io.hpp>
#include <inswb/devices/site_source.hpp>
#include <string>

#include "formats/ros2/cdr.hpp"
#include "session_yaml.hpp"

namespace {

std::filesystem::path scratch(const char* name) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("inswb_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir / name;
}

void write(const std::filesystem::path& p, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// The first byte picks reader options, so that one corpus explores units, --rate and windows.
inswb::ReadOptions options_from(std::uint8_t b) {
  inswb::ReadOptions o;
  if (b & 1) o.rate_hz = 100.0;
  if (b & 2) o.start_s = 0.5;
  if (b & 4) o.end_s = 3.0;
  if (b & 8) o.gyro_unit = inswb::GyroUnit::kDegS;
  if (b & 16) o.accel_unit = inswb::AccelUnit::kG;
  return o;
}

[[maybe_unused]] void read_log(const std::uint8_t* data, std::size_t size, inswb::LogFormat format, const char* name) {
  if (size == 0) return;
  const auto p = scratch(name);
  write(p, data + 1, size - 1);
  inswb::ReadOptions o = options_from(data[0]);
  o.format = format;
  if (format == inswb::LogFormat::kColumns)
    o.columns = inswb::parse_column_spec((data[0] & 1) ? "gx,gy,gz,ax,ay,az" : "t,gx,gy,gz,ax,ay,az");
  if (format != inswb::LogFormat::kCsv && format != inswb::LogFormat::kColumns) o.rate_hz.reset();
  if (format != inswb::LogFormat::kCsv && format != inswb::LogFormat::kColumns)
    o.gyro_unit.reset(), o.accel_unit.reset();
  if (format == inswb::LogFormat::kNovatel && (data[0] & 32)) o.novatel_imu = 32;  // RAWIMUS needs a type
  if (format == inswb::LogFormat::kNovatel && (data[0] & 64)) o.start_gps_s = 3600.5;
  try {
    inswb::read_imu_log_lenient(p, o);
  } catch (const inswb::InputError&) {
  }
  if (format == inswb::LogFormat::kBinary) {
    try {
      const inswb::MappedBinaryLog m(p);
    } catch (const inswb::InputError&) {
    }
  }
}

template <typename F>
[[maybe_unused]] void load(const std::uint8_t* data, std::size_t size, const char* name, F&& f) {
  const auto p = scratch(name);
  write(p, data, size);
  try {
    f(p);
  } catch (const inswb::InputError&) {
  }
}

// CDR bytes decoded as each message inswb reads, and the same bytes taken as a topic's definition
// text: the decoders return a reason, the check a message; neither may throw or read out of bounds.
[[maybe_unused]] void cdr_messages(const std::uint8_t* data, std::size_t size) {
  namespace ros2 = inswb::detail::ros2;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  ros2::ImuMessage imu;
  ros2::TemperatureMessage temp;
  (void)ros2::decode(bytes, imu);
  (void)ros2::decode(bytes, temp);
  ros2::Topic t;
  t.name = "/imu";
  t.type = "sensor_msgs/msg/Imu";
  t.encoding = "cdr";
  t.schema_encoding = size > 0 && (data[0] & 1) ? "ros2idl" : "ros2msg";
  t.schema.assign(bytes);
  (void)ros2::check_topic(t, ros2::MessageType::kImu);
  t.type = "sensor_msgs/msg/Temperature";
  (void)ros2::check_topic(t, ros2::MessageType::kTemperature);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace inswb;
#if INSWB_FUZZ_TARGET == 1
  read_log(data, size, LogFormat::kCsv, "log.csv");
#elif INSWB_FUZZ_TARGET == 2
  read_log(data, size, LogFormat::kColumns, "log.txt");
#elif INSWB_FUZZ_TARGET == 3
  read_log(data, size, LogFormat::kKfGins, "log.txt");
#elif INSWB_FUZZ_TARGET == 4
  read_log(data, size, LogFormat::kPsins, "log.imu");
#elif INSWB_FUZZ_TARGET == 5
  read_log(data, size, LogFormat::kBinary, "log.bin");
#elif INSWB_FUZZ_TARGET == 6
  load(data, size, "ref.csv", [](const auto& p) { read_reference_attitude(p); });
#elif INSWB_FUZZ_TARGET == 7
  load(data, size, "profile.yaml", [](const auto& p) { app::load_profile(p); });
#elif INSWB_FUZZ_TARGET == 8
  load(data, size, "scenario.yaml", [](const auto& p) { app::load_scenario(p); });
#elif INSWB_FUZZ_TARGET == 9
  load(data, size, "plan.yaml", [](const auto& p) {
    try {
      app::load_table_plan(p);
    } catch (const InputError&) {
    }
    app::load_pose_plan(p);
  });
#elif INSWB_FUZZ_TARGET == 10
  load(data, size, "calibration.json", [](const auto& p) { app::load_calibration(p); });
#elif INSWB_FUZZ_TARGET == 11
  load(data, size, "noise.json", [](const auto& p) { app::load_noise_file(p.string()); });
#elif INSWB_FUZZ_TARGET == 12
  load(data, size, "session.yaml", [](const auto& p) { app::detail::load_session(p, scratch("session_out")); });
#elif INSWB_FUZZ_TARGET == 13
  load(data, size, "unit_history.json", [](const auto& p) { app::load_unit_history(p.string()); });
#elif INSWB_FUZZ_TARGET == 14
  read_log(data, size, LogFormat::kNovatel, "log.gps");
#elif INSWB_FUZZ_TARGET == 15
  read_log(data, size, LogFormat::kRosbag, "log.bag");
#elif INSWB_FUZZ_TARGET == 16
  load(data, size, "site.gps", [](const auto& p) { read_site_fix(p); });
#elif INSWB_FUZZ_TARGET == 17
  read_log(data, size, LogFormat::kMcap, "log.mcap");
#elif INSWB_FUZZ_TARGET == 18
  cdr_messages(data, size);
#else
#error "INSWB_FUZZ_TARGET must name a target (tests/fuzz/CMakeLists.txt)"
#endif
  return 0;
}
