// ROS 2 messages and bags as logs: CDR bytes laid out by hand (XCDR1, both byte orders, the
// padding after a frame_id), the check of a topic's definition, and the Foxglove-written MCAP
// fixtures (tests/fixtures/ros2, made by @mcap/core) read back as the CSV they were made from.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <string>

#include "formats/ros2/cdr.hpp"
#include "formats/ros2/mcap_file.hpp"
#include "formats/ros2/mcap_prefetch.hpp"
#include "formats/ros2/message_source.hpp"
#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;
namespace ros2 = detail::ros2;

std::string error_of(const std::filesystem::path& p, const ReadOptions& o = {}) {
  return testsupport::read_error(p, o);
}

// Bytes in a chosen order, written field by field as the CDR rules lay them out.
struct Bytes {
  bool big = false;
  std::string s;
  void raw(const void* p, std::size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big) std::reverse(b.begin(), b.end());
    s += b;
  }
  void u32(std::uint32_t v) { raw(&v, 4); }
  void i32(std::int32_t v) { raw(&v, 4); }
  void f64(double v) { raw(&v, 8); }
  void pad(std::size_t n) { s.append(n, '\0'); }
};

// sensor_msgs/msg/Imu with a frame_id of `frame` (its length decides the padding before the
// first double: counted from the end of the 4-byte encapsulation header).
std::string imu_bytes(bool big, const std::string& frame, std::size_t padding) {
  Bytes b{big, {}};
  b.s = big ? std::string("\x00\x00\x00\x00", 4) : std::string("\x00\x01\x00\x00", 4);
  b.i32(1700000000);
  b.u32(500000000);
  b.u32(static_cast<std::uint32_t>(frame.size() + 1));
  b.s += frame;
  b.s += '\0';
  b.pad(padding);
  for (double q : {0.0, 0.0, 0.0, 1.0}) b.f64(q);
  for (int i = 0; i < 9; ++i) b.f64(i == 0 ? -1.0 : 0.0);
  for (double w : {0.1, -0.2, 0.3}) b.f64(w);
  for (int i = 0; i < 9; ++i) b.f64(0.0);
  for (double f : {0.01, 0.02, 9.81}) b.f64(f);
  for (int i = 0; i < 9; ++i) b.f64(0.0);
  return b.s;
}

TEST(Cdr, ImuLittleAndBigEndianWithTheirPadding) {
  // "imu": 4 + 4 + 4 + 4 bytes of header → the doubles start at offset 16, no padding;
  // "imu_link": 4 + 4 + 4 + 9 = 21 → 3 bytes of padding to 24.
  for (const bool big : {false, true}) {
    for (const auto& [frame, padding] : {std::pair<std::string, std::size_t>{"imu", 0}, {"imu_link", 3}}) {
      const std::string bytes = imu_bytes(big, frame, padding);
      EXPECT_EQ(bytes.size(), 4 + 12 + frame.size() + 1 + padding + 37 * 8);
      ros2::ImuMessage m;
      ASSERT_EQ(ros2::decode(bytes, m), nullptr) << big << frame;
      EXPECT_EQ(m.stamp.sec, 1700000000);
      EXPECT_EQ(m.stamp.nanosec, 500000000u);
      EXPECT_EQ(m.stamp.ns(), 1700000000500000000LL);
      EXPECT_EQ(m.angular_velocity[0], 0.1);
      EXPECT_EQ(m.angular_velocity[1], -0.2);
      EXPECT_EQ(m.angular_velocity[2], 0.3);
      EXPECT_EQ(m.linear_acceleration[2], 9.81);
    }
  }
}

TEST(Cdr, BrokenImuBytesAreRefusedWithTheirReason) {
  const std::string good = imu_bytes(false, "imu", 0);
  ros2::ImuMessage m;
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{10}, std::size_t{20}, good.size() - 1}) {
    const char* why = ros2::decode(std::string_view(good).substr(0, cut), m);
    ASSERT_NE(why, nullptr) << cut;
  }
  EXPECT_THAT(ros2::decode(good.substr(0, 30), m), HasSubstr("orientation"));
  EXPECT_THAT(ros2::decode(good + std::string(8, '\0'), m), HasSubstr("another message definition"));
  std::string xcdr2 = good;
  xcdr2[1] = 0x07;
  EXPECT_THAT(ros2::decode(xcdr2, m), HasSubstr("XCDR2"));
  std::string long_frame = good;
  long_frame[15] = '\x7f';  // frame_id length (bytes 12-15, LE) far past the message
  EXPECT_THAT(ros2::decode(long_frame, m), HasSubstr("frame_id"));
  std::string nanosec = good;
  const std::uint32_t big_ns = 1'000'000'000u;
  std::memcpy(&nanosec[8], &big_ns, 4);
  EXPECT_THAT(ros2::decode(nanosec, m), HasSubstr("nanosec"));
}

TEST(Cdr, Temperature) {
  Bytes b{false, std::string("\x00\x01\x00\x00", 4)};
  b.i32(5);
  b.u32(7);
  b.u32(2);
  b.s += "t";
  b.s += '\0';
  b.pad(2);  // 4 + 4 + 4 + 2 = 14 → 16
  b.f64(23.5);
  b.f64(0.01);
  ros2::TemperatureMessage t;
  ASSERT_EQ(ros2::decode(b.s, t), nullptr);
  EXPECT_EQ(t.temperature_degC, 23.5);
  EXPECT_EQ(t.variance, 0.01);
  EXPECT_EQ(t.stamp.ns(), 5'000'000'007LL);
}

const char* kImuDefinition =
    "# comment\nstd_msgs/Header header # stamp\n\ngeometry_msgs/Quaternion orientation\n"
    "float64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\n"
    "float64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\n"
    "float64[9] linear_acceleration_covariance\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";

ros2::Topic imu_topic(std::string schema, std::string encoding = "ros2msg") {
  ros2::Topic t;
  t.name = "/imu";
  t.type = "sensor_msgs/msg/Imu";
  t.encoding = "cdr";
  t.schema_encoding = std::move(encoding);
  t.schema = std::move(schema);
  return t;
}

TEST(MsgDefinition, TheImuDefinitionPassesAndAnotherIsRefusedByField) {
  EXPECT_EQ(ros2::check_topic(imu_topic(kImuDefinition), ros2::MessageType::kImu), "");
  EXPECT_EQ(ros2::check_topic(imu_topic("", ""), ros2::MessageType::kImu), "");  // a .db3: type only
  std::string f32 = kImuDefinition;
  f32.replace(f32.find("float64[9] orientation_covariance"), 7, "float32");
  EXPECT_THAT(ros2::check_topic(imu_topic(f32), ros2::MessageType::kImu),
              HasSubstr("field 3: 'float32[9] orientation_covariance'"));
  std::string header = kImuDefinition;
  header.replace(header.find("string frame_id"), 15, "uint32 seq\nstring frame_id");
  EXPECT_THAT(ros2::check_topic(imu_topic(header), ros2::MessageType::kImu), HasSubstr("std_msgs/Header"));
  ros2::Topic other = imu_topic("");
  other.type = "sensor_msgs/msg/MagneticField";
  EXPECT_THAT(ros2::check_topic(other, ros2::MessageType::kImu), HasSubstr("carries sensor_msgs/msg/MagneticField"));
  ros2::Topic json = imu_topic("{}", "jsonschema");
  EXPECT_THAT(ros2::check_topic(json, ros2::MessageType::kImu), HasSubstr("'jsonschema'"));
  ros2::Topic ros1 = imu_topic("");
  ros1.encoding = "ros1";
  EXPECT_THAT(ros2::check_topic(ros1, ros2::MessageType::kImu), HasSubstr("'ros1'-encoded"));
}

std::filesystem::path fixture(const std::string& name) {
  return testsupport::source_dir() / "tests/fixtures/ros2" / name;
}

constexpr std::int64_t kT0Ns = 1'700'000'000'000'000'000LL;  // the fixtures' t0 (their README)

// The MCAP holds the CSV's rows: stamps t0 + t, values the same doubles once FLU is back in FRD.
void expect_rows_of_csv(const ImuLog& bag, const ImuLog& csv, std::size_t rows, std::int64_t offset_ns = kT0Ns) {
  ASSERT_EQ(bag.size(), rows);
  ASSERT_GE(csv.size(), rows);
  for (std::size_t i = 0; i < rows; ++i) {
    ASSERT_EQ(bag.t_ns[i], csv.t_ns[i] + offset_ns) << i;
    for (int c = 0; c < kChannelCount; ++c) ASSERT_EQ(bag.channel[c][i], csv.channel[c][i]) << i << " " << c;
  }
}

TEST(Ros2Mcap, EveryCompressionReadsAsTheCsvOfItsSamples) {
  for (const char* log : {"static", "accel"}) {
    const ImuLog csv = read_imu_log(fixture(std::string(log) + ".csv"), {});
    for (const char* compression : {"none", "lz4", "zstd"}) {
      const auto path = fixture(std::string(log) + "_" + compression + ".mcap");
      const ReadResult r = read_imu_log_lenient(path, {});
      EXPECT_EQ(r.format, LogFormat::kMcap) << path;
      EXPECT_TRUE(r.anomalies.empty());
      EXPECT_TRUE(r.log.notes.empty()) << r.log.notes.front();
      EXPECT_EQ(r.log.time_base, TimeBase::kUnix);
      EXPECT_EQ(r.log.device, "ROS 2 topic /imu");
      expect_rows_of_csv(r.log, csv, csv.size());
      ASSERT_TRUE(r.log.stamp_lag);  // log_time = stamp + 1 ms in every fixture
      EXPECT_NEAR(r.log.stamp_lag->median_s, 1e-3, 1e-9);
      EXPECT_NEAR(r.log.stamp_lag->max_s, 1e-3, 1e-9);
    }
  }
}

TEST(Ros2Mcap, LayoutsAndByteOrdersReadAsTheCsv) {
  const ImuLog csv = read_imu_log(fixture("static.csv"), {});
  for (const char* name : {"unchunked.mcap", "nosummary.mcap", "noindex.mcap", "bigendian.mcap"}) {
    const ReadResult r = read_imu_log_lenient(fixture(name), {});
    EXPECT_TRUE(r.log.notes.empty()) << name << ": " << r.log.notes.front();
    expect_rows_of_csv(r.log, csv, 50);
  }
}

// REP-103 to FRD pinned by hand: the first static row's FLU message holds (gx, -gy, -gz), so the
// log gets the CSV's FRD values back; a profile that declares its axes takes the message as is.
TEST(Ros2Mcap, Rep103AxesBecomeFrdUnlessTheProfileMapsThem) {
  const ImuLog csv = read_imu_log(fixture("static.csv"), {});
  ReadOptions as_given;
  as_given.C_s_b = Eigen::Matrix3d::Identity();
  const ImuLog raw = read_imu_log(fixture("static_zstd.mcap"), as_given);
  EXPECT_EQ(raw[Channel::kAx][0], csv[Channel::kAx][0]);
  EXPECT_EQ(raw[Channel::kAy][0], -csv[Channel::kAy][0]);
  EXPECT_EQ(raw[Channel::kAz][0], -csv[Channel::kAz][0]);
  EXPECT_GT(raw[Channel::kAz][0], 9.7);  // FLU at rest, level: +g up
  EXPECT_EQ(raw[Channel::kGz][0], -csv[Channel::kGz][0]);
}

TEST(Ros2Mcap, ZeroStampsFallBackToTheLogTimeWithANote) {
  const ImuLog csv = read_imu_log(fixture("static.csv"), {});
  const ReadResult r = read_imu_log_lenient(fixture("zerostamps.mcap"), {});
  ASSERT_EQ(r.log.notes.size(), 1u);
  EXPECT_THAT(r.log.notes[0], HasSubstr("header.stamp is zero"));
  expect_rows_of_csv(r.log, csv, 50, kT0Ns + 1'000'000);
  EXPECT_FALSE(r.log.stamp_lag);
}

TEST(Ros2Mcap, TopicChoice) {
  EXPECT_THAT(error_of(fixture("two_imu.mcap")),
              HasSubstr("several sensor_msgs/msg/Imu topics: give --topic, one of /imu (sensor_msgs/msg/Imu), /imu2"));
  ReadOptions second;
  second.topic = "/imu2";
  EXPECT_EQ(read_imu_log(fixture("two_imu.mcap"), second).size(), 25u);
  EXPECT_EQ(read_imu_log(fixture("with_string.mcap"), {}).size(), 50u);
  ReadOptions status;
  status.topic = "/status";
  EXPECT_THAT(error_of(fixture("with_string.mcap"), status), HasSubstr("carries std_msgs/msg/String"));
  ReadOptions missing;
  missing.topic = "/nope";
  EXPECT_THAT(error_of(fixture("with_string.mcap"), missing), HasSubstr("no topic '/nope'; its topics: /imu"));
  EXPECT_THAT(error_of(fixture("wrong_type.mcap")), HasSubstr("no sensor_msgs/msg/Imu topic"));
  EXPECT_THAT(error_of(fixture("wrong_type.mcap"), missing), HasSubstr("sensor_msgs/msg/MagneticField"));
  ReadOptions units;
  units.gyro_unit = GyroUnit::kDegS;
  EXPECT_THAT(error_of(fixture("static_zstd.mcap"), units), HasSubstr("rad/s and m/s^2 by definition"));
}

// The fixture's thermometer: 20 + 0.5 N degC at t0 + N s, so a sample at t s reads 20 + 0.5 t.
TEST(Ros2Mcap, TemperatureTopicBecomesTheTemperatureChannel) {
  ReadOptions o;
  o.temp_topic = "/imu/temperature";
  const ImuLog log = read_imu_log(fixture("with_temp.mcap"), o);
  ASSERT_EQ(log.temp_degC.size(), log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double t_s = static_cast<double>(log.t_ns[i] - kT0Ns) * 1e-9;
    EXPECT_NEAR(log.temp_degC[i], 20.0 + 0.5 * t_s, 1e-9) << i;
  }
  EXPECT_TRUE(log.notes.empty());
  EXPECT_TRUE(read_imu_log(fixture("with_temp.mcap"), {}).temp_degC.empty());
  ReadOptions wrong;
  wrong.temp_topic = "/imu";
  EXPECT_THAT(error_of(fixture("with_temp.mcap"), wrong), HasSubstr("not sensor_msgs/msg/Temperature"));
  EXPECT_THAT(error_of(fixture("static.csv"), o), HasSubstr("--temp-topic is for ROS bags"));
}

TEST(Ros2Mcap, BatchingDriverShowsInItsStampLag) {
  const ImuLog log = read_imu_log(fixture("batched.mcap"), {});
  ASSERT_TRUE(log.stamp_lag);
  EXPECT_NEAR(log.stamp_lag->min_s, 5e-3, 1e-9);
  EXPECT_NEAR(log.stamp_lag->max_s, 25e-3, 1e-9);
  EXPECT_EQ(log.stamp_lag->samples, 50u);
}

// A recorder killed mid-file: every cut either reads a prefix of the samples (with a note) or is
// refused as bad input; nothing else.
TEST(Ros2Mcap, AFileCutShortReadsUpToItsLastWholeRecord) {
  const ImuLog whole = read_imu_log(fixture("static_zstd.mcap"), {});
  std::ifstream in(fixture("static_zstd.mcap"), std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  const auto dir = testsupport::temp_dir("ros2_cut");
  std::size_t prefixes = 0;
  for (std::size_t cut = 8; cut < bytes.size(); cut += 997) {
    const auto p = dir / "cut.mcap";
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(cut));
    try {
      const ReadResult r = read_imu_log_lenient(p, {});
      ASSERT_FALSE(r.log.notes.empty()) << cut;
      EXPECT_THAT(r.log.notes.front(), HasSubstr("forward scan"));
      ASSERT_LE(r.log.size(), whole.size());
      for (std::size_t i = 0; i < r.log.size(); ++i) ASSERT_EQ(r.log.t_ns[i], whole.t_ns[i]);
      ++prefixes;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("cut.mcap")) << cut;
    }
  }
  EXPECT_GT(prefixes, 20u);
  std::filesystem::remove_all(dir);
}

// Bags the tests' Python writer makes of static.csv, then altered with the sqlite3 shell or a text
// edit as a foreign or broken recorder would leave them.
class Ros2Altered : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testsupport::temp_dir("ros2_altered"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path bag(const std::string& name, const std::string& args) {
    const auto out = dir_ / name;
    const std::string cmd = "/usr/bin/python3 " +
                            (testsupport::source_dir() / "tests/support/csv_to_rosbag2.py").string() + " " +
                            fixture("static.csv").string() + " " + out.string() + " " + args;
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return out;
  }
  static void sql(const std::filesystem::path& db, const std::string& statement) {
    const std::string cmd = "sqlite3 " + db.string() + " \"" + statement + "\"";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  std::filesystem::path dir_;
};

// A count from the file is a hint: 2^64 − 1 messages announced for 600 reserves nothing absurd.
TEST_F(Ros2Altered, AnAbsurdMessageCountIsOnlyAHint) {
  const auto folder = bag("huge_count", "--folder --layout iron");
  std::ifstream in(folder / "metadata.yaml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  in.close();
  std::size_t replaced = 0;
  for (std::size_t at = text.find("message_count: 600"); at != std::string::npos;
       at = text.find("message_count: 600", at)) {
    text.replace(at, 18, "message_count: 18446744073709551615");
    ++replaced;
  }
  ASSERT_GT(replaced, 0u);
  std::ofstream(folder / "metadata.yaml", std::ios::trunc) << text;
  EXPECT_EQ(read_imu_log(folder, {}).size(), 600u);
}

// A driver stamping with the time since boot: the lag is ~1.7e9 s, and its jitter of a few
// microseconds is still seen (the lags are kept relative to the first), with a note.
TEST_F(Ros2Altered, StampsOnAnotherClockKeepTheirLagResolutionAndSayIt) {
  const auto db = bag("boot.db3", "--t0 100");
  sql(db, "UPDATE messages SET timestamp = timestamp + 1700000000000000000 + (id % 3) * 1000");
  const ImuLog log = read_imu_log(db, {});
  ASSERT_TRUE(log.stamp_lag);
  EXPECT_NEAR(log.stamp_lag->min_s, 1.7e9 + 1e-3, 1e-6);
  EXPECT_NEAR(log.stamp_lag->max_s - log.stamp_lag->min_s, 2e-6, 1e-7);
  ASSERT_EQ(log.notes.size(), 1u);
  EXPECT_THAT(log.notes[0], HasSubstr("another clock"));
  EXPECT_EQ(log.t_ns.front(), 100'100'000'000LL);  // the samples keep their stamps (t0 100 s + 0.1 s)
}

// Rows replayed out of their stamps' order (rosbag2 replays by timestamp): the sample that goes back
// is named by its message number on the topic (row 3 now plays second, so message 3 is row 2, stamped
// before it), not by a line the bag does not have.
TEST_F(Ros2Altered, ATimeGoingBackIsNamedByItsMessage) {
  const auto db = bag("back.db3", "");
  sql(db, "UPDATE messages SET timestamp = timestamp - 150000000 WHERE id = 3");
  EXPECT_THAT(error_of(db), HasSubstr("back.db3: ROS 2 topic /imu, message 3: time goes backwards"));
}

// CDR of a sensor_msgs/msg/Temperature laid out by hand, as hex for the sqlite3 shell.
std::string temperature_hex(double degC) {
  Bytes b{false, std::string("\x00\x01\x00\x00", 4)};
  b.i32(1700000001);
  b.u32(0);
  b.u32(4);
  b.s += "imu";
  b.s += '\0';
  b.f64(degC);
  b.f64(0.01);
  static const char* kHex = "0123456789ABCDEF";
  std::string hex;
  for (const unsigned char c : b.s) hex += std::string{kHex[c >> 4], kHex[c & 15]};
  return hex;
}

TEST_F(Ros2Altered, ATemperatureThatIsNoneIsRefusedByItsMessage) {
  const auto db = bag("nan_temp.db3", "--temp-topic /imu/temperature");
  sql(db, "UPDATE messages SET data = X'" + temperature_hex(std::nan("")) +
              "' WHERE id = (SELECT MIN(m.id) FROM messages m JOIN topics t ON m.topic_id = t.id WHERE t.name = "
              "'/imu/temperature')");
  ReadOptions o;
  o.temp_topic = "/imu/temperature";
  EXPECT_THAT(error_of(db, o), ::testing::AllOf(HasSubstr("messages row"), HasSubstr("is not a temperature")));
  sql(db, "UPDATE messages SET data = X'" + temperature_hex(-300.0) +
              "' WHERE topic_id = (SELECT id FROM topics WHERE name = '/imu/temperature')");
  EXPECT_THAT(error_of(db, o), HasSubstr("below -273.15"));
}

// The chunks are decompressed ahead on a second thread: a corrupted third chunk still lets the
// messages of the first two through, in order, and its error names that chunk when the pass
// reaches it.
TEST(Ros2Mcap, AChunkReadAheadFailsInItsTurn) {
  std::ifstream in(fixture("static_zstd.mcap"), std::ios::binary);
  std::string bytes(std::istreambuf_iterator<char>(in), {});
  std::vector<std::uint64_t> chunks, ends;               // Chunk records: where they start and end
  for (std::uint64_t at = 8; at + 9 <= bytes.size();) {  // after the magic: op u8, length u64, content
    std::uint64_t length = 0;
    std::memcpy(&length, &bytes[at + 1], 8);
    if (static_cast<unsigned char>(bytes[at]) == 0x06) {
      chunks.push_back(at);
      ends.push_back(at + 9 + length);
    }
    if (static_cast<unsigned char>(bytes[at]) == 0x0F) break;  // Data End
    at += 9 + length;
  }
  ASSERT_GE(chunks.size(), 4u);
  bytes[ends[2] - 40] ^= 0x5a;  // inside the third chunk's compressed records (its record's end)
  const auto dir = testsupport::temp_dir("ros2_ahead");
  const auto p = dir / "bad_third_chunk.mcap";
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const auto source = ros2::open_mcap(p);
  std::vector<std::int64_t> times;
  try {
    source->read({0}, [&](const ros2::Message& m) { times.push_back(m.log_time_ns); });
    ADD_FAILURE() << "the corrupted chunk was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("Chunk at byte " + std::to_string(chunks[2])));
  }
  ASSERT_GT(times.size(), 0u);
  EXPECT_LT(times.size(), 600u);
  for (std::size_t i = 1; i < times.size(); ++i) ASSERT_LT(times[i - 1], times[i]);
  const ImuLog whole = read_imu_log(fixture("static_zstd.mcap"), {});
  EXPECT_EQ(times.front(), whole.t_ns.front() + 1'000'000);  // the first message's log time
  std::filesystem::remove_all(dir);
}

// The worker's batches, small enough that every hand-over path is taken (one or two chunks a
// batch, a chunk asked out of turn, the same chunk twice): each chunk's records are the bytes
// chunk_records gives without it. (ThreadSanitizer runs this too: build-tsan in the note.)
TEST(Ros2Mcap, ChunksReadAheadAreTheChunksRecords) {
  namespace mcap = ros2::mcap;
  std::ifstream in(fixture("static_lz4.mcap"), std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  const mcap::Place place{fixture("static_lz4.mcap"), std::nullopt, 0};
  std::vector<mcap::Record> chunks;
  mcap::Record r;
  for (std::uint64_t at = 8; mcap::frame(bytes, at, r) == mcap::Framing::kWhole && r.op != mcap::kDataEnd; at = r.end())
    if (r.op == mcap::kChunk) chunks.push_back(r);
  ASSERT_GE(chunks.size(), 5u);
  std::vector<std::string> expected;
  for (const mcap::Record& c : chunks) {
    std::string buffer;
    expected.emplace_back(mcap::chunk_records(c, mcap::parse_chunk(c, place), place, buffer));
  }
  for (const std::uint64_t batch : {std::uint64_t{1}, std::uint64_t{40'000}, std::uint64_t{1} << 20}) {
    mcap::ChunkPrefetcher prefetch(bytes, place, batch);
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < chunks.size(); ++i) order.push_back(i);
    order.insert(order.begin() + 3, 1);  // out of turn
    order.insert(order.begin() + 5, 3);  // the same chunk again
    for (const std::size_t i : order) ASSERT_EQ(prefetch.records_of(chunks[i]), expected[i]) << batch << " " << i;
  }
}

TEST(Ros2Formats, GuessedFromTheBytesAndFoldersAreBagsOnly) {
  EXPECT_EQ(guess_format(fixture("static_zstd.mcap"), {}), LogFormat::kMcap);
  EXPECT_EQ(parse_log_format("mcap"), LogFormat::kMcap);
  EXPECT_EQ(parse_log_format("rosbag2"), LogFormat::kRosbag2);
  const auto dir = testsupport::temp_dir("ros2_folder");
  EXPECT_THAT(error_of(dir), HasSubstr("is a folder without metadata.yaml"));
  ReadOptions csv;
  csv.format = LogFormat::kCsv;
  EXPECT_THAT(error_of(dir, csv), HasSubstr("is a folder, not a csv file"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb
