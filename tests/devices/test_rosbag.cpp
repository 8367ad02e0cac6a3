// ROS 1 bags written by ROS's own python3-rosbag (tests/support/csv_to_rosbag.py) from a CSV of
// simulated samples: the bag reads back as the same samples in FRD, and broken bags are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>

#include "read_error.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::filesystem::path& p, const ReadOptions& o = {}) {
  return testsupport::read_error(p, o);
}

class Rosbag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("rosbag");
    SimulationConfig c;
    c.rate_hz = 400.0;
    c.site = {units::deg_to_rad(47.4), 0.0, 0.0};
    c.motion.C_b_n0 = Eigen::Matrix3d::Identity();
    c.motion.segments.push_back({MotionSegment::Kind::kHold, 5.0});
    c.gyro_noise.white = 1e-4;
    c.accel_noise.white = 1e-3;
    log_ = simulate(c).log;
    write_imu_log(log_, dir_ / "imu.csv", LogFormat::kCsv);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static int to_bag(const std::string& name, const std::string& args) {
    const std::string cmd = "/usr/bin/python3 " +
                            (testsupport::source_dir() / "tests/support/csv_to_rosbag.py").string() + " " +
                            (dir_ / "imu.csv").string() + " " + (dir_ / name).string() + " " + args;
    return std::system(cmd.c_str());
  }
  static std::filesystem::path dir_;
  static ImuLog log_;
};
std::filesystem::path Rosbag::dir_;
ImuLog Rosbag::log_;

TEST_F(Rosbag, SameSamplesInFrdAtEveryCompression) {
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string name = std::string(compression) + ".bag";
    ASSERT_EQ(to_bag(name, std::string("--compression ") + compression), 0);
    const ReadResult r = read_imu_log_lenient(dir_ / name, {});
    EXPECT_EQ(r.format, LogFormat::kRosbag) << compression;
    EXPECT_TRUE(r.anomalies.empty());
    ASSERT_EQ(r.log.size(), log_.size()) << compression;
    EXPECT_EQ(r.log.time_base, TimeBase::kUnix);
    EXPECT_EQ(r.log.t_ns.front(), 1'700'000'000'000'000'000LL + log_.t_ns.front());
    for (std::size_t k = 0; k < log_.size(); k += 37) {
      EXPECT_EQ(r.log.t_ns[k] - r.log.t_ns[0], log_.t_ns[k] - log_.t_ns[0]);
      for (int c = 0; c < kChannelCount; ++c)
        EXPECT_EQ(r.log.channel[c][k], log_.channel[c][k]) << compression << " " << c;
    }
    // FRD level: the specific force points up, −g on z, whatever REP-103 said in the bag.
    EXPECT_LT(r.log[Channel::kAz][0], -9.7);
  }
}

TEST_F(Rosbag, ZeroStampsFallBackToRecordTimeAndSayIt) {
  ASSERT_EQ(to_bag("zero.bag", "--zero-stamps"), 0);
  const ImuLog log = read_imu_log(dir_ / "zero.bag", {});
  EXPECT_EQ(log.t_ns.front(),
            1'700'000'000'000'000'000LL + log_.t_ns.front() + 1'000'000);  // record time = stamp + 1 ms
  ASSERT_EQ(log.notes.size(), 1u);
  EXPECT_THAT(log.notes[0], HasSubstr("record times"));
}

// The writer's thermometer: 20 + 0.5 N degC at t0 + N s (N = 1 ... 5), so a sample at t s between
// two readings reads 20 + 0.5 t, and the samples before the first take 20.5.
TEST_F(Rosbag, TemperatureTopicBecomesTheTemperatureChannel) {
  ASSERT_EQ(to_bag("temp.bag", "--temp-topic /imu/temperature"), 0);
  ReadOptions o;
  o.temp_topic = "/imu/temperature";
  const ImuLog log = read_imu_log(dir_ / "temp.bag", o);
  ASSERT_EQ(log.temp_degC.size(), log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double t_s = static_cast<double>(log.t_ns[i] - 1'700'000'000'000'000'000LL) * 1e-9;
    EXPECT_NEAR(log.temp_degC[i], t_s < 1.0 ? 20.5 : 20.0 + 0.5 * t_s, 1e-9) << i;
  }
  EXPECT_TRUE(log.notes.empty());
  o.temp_topic = "/imu";
  EXPECT_THAT(error_of(dir_ / "temp.bag", o), HasSubstr("carries sensor_msgs/Imu, not sensor_msgs/Temperature"));
  o.temp_topic = "/nope";
  EXPECT_THAT(error_of(dir_ / "temp.bag", o), HasSubstr("no topic '/nope'"));
}

TEST_F(Rosbag, TopicChoice) {
  ASSERT_EQ(to_bag("two.bag", "--extra-topic /imu2"), 0);
  EXPECT_THAT(error_of(dir_ / "two.bag"), HasSubstr("several sensor_msgs/Imu topics"));
  ReadOptions o;
  o.topic = "/imu2";
  EXPECT_EQ(read_imu_log(dir_ / "two.bag", o).size(), log_.size());
  o.topic = "/notes";
  EXPECT_THAT(error_of(dir_ / "two.bag", o), HasSubstr("std_msgs/String, not sensor_msgs/Imu"));
  o.topic = "/nope";
  EXPECT_THAT(error_of(dir_ / "two.bag", o), HasSubstr("no topic '/nope'"));
}

TEST_F(Rosbag, BrokenBagsAreRefusedWithAMessage) {
  ASSERT_EQ(to_bag("good.bag", "--compression lz4"), 0);
  std::string bytes;
  {
    std::ifstream in(dir_ / "good.bag", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (const std::size_t keep : {bytes.size() / 2, std::size_t{4200}, std::size_t{20}}) {
    const auto p = dir_ / ("cut" + std::to_string(keep) + ".bag");
    testsupport::write_text(p, bytes.substr(0, keep));
    const std::string e = error_of(p);
    EXPECT_THAT(e, HasSubstr(p.string())) << keep;
    EXPECT_NE(e, "no error") << keep;
  }
  // A recording that was never closed has no index (index_pos 0): rosbag's reindex is named.
  std::string unindexed = bytes;
  const std::size_t at = unindexed.find("index_pos=");
  ASSERT_NE(at, std::string::npos);
  unindexed.replace(at + 10, 8, std::string(8, '\0'));
  testsupport::write_text(dir_ / "unindexed.bag", unindexed);
  EXPECT_THAT(error_of(dir_ / "unindexed.bag"), HasSubstr("rosbag reindex"));
  testsupport::write_text(dir_ / "v1.bag", "#ROSBAG V1.2\nfoo");
  EXPECT_THAT(error_of(dir_ / "v1.bag"), HasSubstr("version 2.0"));
  ReadOptions units;
  units.gyro_unit = GyroUnit::kDegS;
  EXPECT_THAT(error_of(dir_ / "good.bag", units), HasSubstr("rad/s and m/s^2 by definition"));
}

// Issue 24: a message of another type on the Imu topic was "Buffer Overrun". Python's rosbag
// writes it under the topic's first (sensor_msgs/Imu) connection, so its bytes are the evidence:
// the topic, the message, what they are and what was expected are named.
TEST_F(Rosbag, AnotherMessageOnTheImuTopicIsNamed) {
  testsupport::write_text(
      dir_ / "mixed.py",
      "import sys, rosbag, rospy\n"
      "from sensor_msgs.msg import Imu\n"
      "from std_msgs.msg import String\n"
      "with rosbag.Bag(sys.argv[1], 'w') as bag:\n"
      "    for k in range(3):\n"
      "        m = Imu()\n"
      "        m.header.stamp = rospy.Time(1700000000, k * 10000000)\n"
      "        m.linear_acceleration.z = 9.8\n"
      "        bag.write('/imu', m, m.header.stamp)\n"
      "    bag.write('/imu', String(data='calibration started'), rospy.Time(1700000000, 30000000))\n");
  const std::string cmd = "/usr/bin/python3 " + (dir_ / "mixed.py").string() + " " + (dir_ / "mixed.bag").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string e = error_of(dir_ / "mixed.bag");
  EXPECT_THAT(e, HasSubstr("mixed.bag:4:"));
  EXPECT_THAT(e,
              HasSubstr("topic '/imu', message 4: 23 bytes that are not a sensor_msgs/Imu (one takes at least 312)"));
  EXPECT_THAT(e, HasSubstr("a std_msgs/String by its bytes ('calibration started')"));
  EXPECT_THAT(e, HasSubstr("sensor_msgs/Imu was expected"));
}

}  // namespace
}  // namespace inswb
