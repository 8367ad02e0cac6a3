// ROS 2 messages and bags as logs: CDR bytes laid out by hand (XCDR1, both byte orders, the
// padding after a frame_id), the check of a topic's definition, and the Foxglove-written MCAP
// fixtures (tests/fixtures/ros2, made by @mcap/core) read back as the CSV they were made from.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <string>

#include "formats/ros2/cdr.hpp"
#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;
namespace ros2 = detail::ros2;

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

}  // namespace
}  // namespace inswb
