// ROS 1 bags (format 2.0) through ROS's own rosbag_storage and roscpp serialization (Debian's
// librosbag-storage-dev, libsensor-msgs-dev): compressed chunks (bz2, lz4) come with them.
// One sensor_msgs/Imu topic; time from header.stamp; axes REP-103 (x forward, y left, z up).
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Temperature.h>

#include <cstring>
#include <inswb/devices/error.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "rosbag_check.hpp"
#include "temperature_match.hpp"
#include "text_readers.hpp"
#include "text_scan.hpp"

namespace inswb::detail {
namespace {

constexpr const char* kImuType = "sensor_msgs/Imu";
constexpr const char* kTemperatureType = "sensor_msgs/Temperature";
std::string topic_list(const std::vector<const rosbag::ConnectionInfo*>& connections) {
  std::string s;
  for (const rosbag::ConnectionInfo* c : connections)
    s += (s.empty() ? "" : ", ") + c->topic + " (" + c->datatype + ")";
  return s.empty() ? "none" : s;
}

const rosbag::ConnectionInfo* pick_topic(const std::filesystem::path& path, const rosbag::Bag& bag,
                                         const std::string& topic) {
  rosbag::View all(bag);
  const std::vector<const rosbag::ConnectionInfo*> connections = all.getConnections();
  std::vector<const rosbag::ConnectionInfo*> imu;
  const rosbag::ConnectionInfo* named = nullptr;
  for (const rosbag::ConnectionInfo* c : connections) {
    if (c->datatype == kImuType) imu.push_back(c);
    if (!topic.empty() && c->topic == topic) named = c;
  }
  if (!topic.empty()) {
    if (!named) fail(path, 0, 0, "the bag has no topic '" + topic + "'; its topics: " + topic_list(connections));
    if (named->datatype != kImuType)
      fail(path, 0, 0, "topic '" + topic + "' carries " + named->datatype + ", not sensor_msgs/Imu");
    return named;
  }
  if (imu.empty()) fail(path, 0, 0, "the bag holds no sensor_msgs/Imu topic; its topics: " + topic_list(connections));
  if (imu.size() > 1)
    fail(path, 0, 0, "the bag holds several sensor_msgs/Imu topics: give --topic, one of " + topic_list(imu));
  return imu.front();
}

// Message `number` of an Imu topic that is no sensor_msgs/Imu: another connection on the topic
// (its type is named), or bytes labelled sensor_msgs/Imu that do not deserialize as one (python's
// rosbag writes every message of a topic under its first connection, whatever its type): their
// size, the Imu's least, and what they read as when they are a std_msgs/String.
std::string not_an_imu(const rosbag::MessageInstance& m, long number, const std::string& why) {
  const std::string where = "topic '" + m.getTopic() + "', message " + std::to_string(number) + ": ";
  if (m.getDataType() != kImuType || m.getMD5Sum() != ros::message_traits::MD5Sum<sensor_msgs::Imu>::value())
    return where + "a " + m.getDataType() + " (MD5 " + m.getMD5Sum() + "), where sensor_msgs/Imu was expected";
  std::string found = "another message type, recorded under the topic's sensor_msgs/Imu connection";
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(stream);
  std::uint32_t length = 0;
  if (bytes.size() >= 4) std::memcpy(&length, bytes.data(), 4);
  if (bytes.size() >= 4 && length == bytes.size() - 4) {
    const std::string text(bytes.begin() + 4, bytes.end());
    found =
        "a std_msgs/String by its bytes ('" + quote(text) + "'), recorded under the topic's sensor_msgs/Imu connection";
  }
  return where + std::to_string(m.size()) + " bytes that are not a sensor_msgs/Imu (one takes at least " +
         std::to_string(ros::serialization::serializationLength(sensor_msgs::Imu())) + "): " + found +
         "; sensor_msgs/Imu was expected" + (why.empty() ? "" : " (roscpp: " + why + ")");
}

// Returns false when the header stamps are zero and the bag's record times were used instead.
bool read_messages(const std::filesystem::path& path, const rosbag::Bag& bag, const rosbag::ConnectionInfo& c,
                   ReadResult& out) {
  if (c.md5sum != ros::message_traits::MD5Sum<sensor_msgs::Imu>::value())
    fail(path, 0, 0, "topic '" + c.topic + "' has sensor_msgs/Imu of another definition (MD5 " + c.md5sum + ")");
  rosbag::View view(bag, rosbag::TopicQuery(c.topic));
  std::array<bool, kChannelCount> present;
  present.fill(true);
  LogBuilder builder(out, present, view.size());
  double values[kChannelCount] = {};
  const long columns[kChannelCount] = {};
  long number = 0;
  bool record_time = false;
  for (const rosbag::MessageInstance& m : view) {
    ++number;
    sensor_msgs::Imu::ConstPtr imu;
    try {
      imu = m.instantiate<sensor_msgs::Imu>();
    } catch (const ros::Exception& e) {  // roscpp's "Buffer Overrun": the bytes are another message
      fail(path, number, 0, not_an_imu(m, number, e.what()));
    }
    if (!imu) fail(path, number, 0, not_an_imu(m, number, ""));
    if (number == 1 && imu->header.stamp.isZero()) record_time = true;
    const ros::Time t = record_time ? m.getTime() : imu->header.stamp;
    values[0] = imu->angular_velocity.x;
    values[1] = imu->angular_velocity.y;
    values[2] = imu->angular_velocity.z;
    values[3] = imu->linear_acceleration.x;
    values[4] = imu->linear_acceleration.y;
    values[5] = imu->linear_acceleration.z;
    builder.add(number, static_cast<std::int64_t>(t.toNSec()), 0, values, columns);
  }
  return !record_time;
}

// A sensor_msgs/Temperature topic (--temp-topic) as the log's temperature channel, matched by time
// (header.stamp, or the record time when it is zero).
void read_temperature(const std::filesystem::path& path, const rosbag::Bag& bag, const std::string& topic,
                      ImuLog& log) {
  rosbag::View all(bag);
  const rosbag::ConnectionInfo* named = nullptr;
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    if (c->topic == topic) named = c;
  if (!named) fail(path, 0, 0, "the bag has no topic '" + topic + "'; its topics: " + topic_list(all.getConnections()));
  if (named->datatype != kTemperatureType)
    fail(path, 0, 0, "topic '" + topic + "' carries " + named->datatype + ", not " + kTemperatureType);
  std::vector<TemperatureReading> readings;
  long number = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    ++number;
    sensor_msgs::Temperature::ConstPtr t;
    try {
      t = m.instantiate<sensor_msgs::Temperature>();
    } catch (const ros::Exception& e) {
      fail(path, number, 0,
           "topic '" + topic + "', message " + std::to_string(number) + ": not a " + kTemperatureType +
               " (roscpp: " + e.what() + ")");
    }
    if (!t)
      fail(path, number, 0,
           "topic '" + topic + "', message " + std::to_string(number) + ": a " + m.getDataType() + ", where " +
               kTemperatureType + " was expected");
    const ros::Time at = t->header.stamp.isZero() ? m.getTime() : t->header.stamp;
    readings.push_back({static_cast<std::int64_t>(at.toNSec()), t->temperature});
  }
  if (std::string note = match_temperature(log, readings, topic); !note.empty()) log.notes.push_back(note);
}

}  // namespace

void read_rosbag(const std::filesystem::path& path, const ReadOptions& options, ReadResult& out) {
  if (options.gyro_unit || options.accel_unit)
    fail(path, 0, 0, "sensor_msgs/Imu is in rad/s and m/s^2 by definition: drop --gyro-unit/--accel-unit");
  if (options.rate_hz) fail(path, 0, 0, "a ROS bag carries its own time stamps: drop --rate");
  out.log.source = path.string();
  out.log.time_base = TimeBase::kUnix;
  check_bag_structure(path);
  try {
    rosbag::Bag bag;
    bag.open(path.string(), rosbag::bagmode::Read);
    const rosbag::ConnectionInfo* c = pick_topic(path, bag, options.topic);
    out.log.device = "ROS topic " + c->topic;
    if (!read_messages(path, bag, *c, out))
      out.log.notes.push_back(
          "topic '" + c->topic +
          "': header.stamp is zero, so the bag's record times are used; they carry the recorder's delay and jitter");
    if (!options.temp_topic.empty()) read_temperature(path, bag, options.temp_topic, out.log);
  } catch (const rosbag::BagUnindexedException&) {
    fail(path, 0, 0, "the bag is unindexed (recording interrupted?): run `rosbag reindex` on a copy first");
  } catch (const ros::Exception& e) {  // rosbag's BagException and roscpp's serialization errors
    fail(path, 0, 0, std::string("not a readable ROS 1 bag: ") + e.what());
  }
  if (out.log.size() == 0) return;
  finish_rep103_log(out, options);
}

}  // namespace inswb::detail
