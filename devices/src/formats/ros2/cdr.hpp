#pragma once
// Private: the two ROS 2 messages inswb reads, decoded from their CDR bytes, and the check of a
// topic's declared type and definition before any message is decoded.
#include <cstdint>
#include <string>
#include <string_view>

#include "message_source.hpp"

namespace inswb::detail::ros2 {

struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  bool is_zero() const { return sec == 0 && nanosec == 0; }
  std::int64_t ns() const { return static_cast<std::int64_t>(sec) * 1'000'000'000LL + nanosec; }
};

/// sensor_msgs/msg/Imu: the stamp and the two vectors (REP-103 body axes, rad/s and m/s^2).
struct ImuMessage {
  Stamp stamp;
  double angular_velocity[3] = {};
  double linear_acceleration[3] = {};
};

/// sensor_msgs/msg/Temperature [°C].
struct TemperatureMessage {
  Stamp stamp;
  double temperature_degC = 0.0;
  double variance = 0.0;
};

/// Decodes XCDR1 (plain CDR, little or big endian, OMG DDS-XTypes 1.3 §7.4.3.4 and the RTPS
/// encapsulation identifiers of DDSI-RTPS 2.3 §10.5). Returns nullptr, or why the bytes are not
/// such a message (a static string).
const char* decode(std::string_view bytes, ImuMessage& out);
const char* decode(std::string_view bytes, TemperatureMessage& out);

enum class MessageType { kImu, kTemperature };
/// "sensor_msgs/msg/Imu", "sensor_msgs/msg/Temperature".
const char* type_name(MessageType type);
/// True when the topic's type names `type` (ROS 2's "pkg/msg/Name"; ROS 1's "pkg/Name" in MCAP
/// files converted from ROS 1 is the same message).
bool names_type(const Topic& topic, MessageType type);
/// Empty when `topic` carries `type` in CDR and its definition (when the storage holds one) has
/// the fields of that message; else why not, for an InputError.
std::string check_topic(const Topic& topic, MessageType type);

}  // namespace inswb::detail::ros2
