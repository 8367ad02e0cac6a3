// A topic's declared type and definition against the messages inswb decodes. ROS 2's .msg
// format (docs.ros.org "Interfaces": fields `type name [default]`, constants `type NAME=value`,
// `#` comments); a recorder stores the definition with its dependencies, each after a line of
// '=' and "MSG: pkg/Name" (the MCAP ros2msg schema encoding, mcap.dev/spec/registry).
#include <algorithm>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "cdr.hpp"
#include "mcap_records.hpp"

namespace inswb::detail::ros2 {
namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;  // (type, name)

// ROS 2's "pkg/msg/Name" and a bare "Header" are the names ROS 1 spells "pkg/Name".
std::string normalized(std::string type) {
  if (type == "Header") return "std_msgs/Header";
  const auto msg = type.find("/msg/");
  if (msg != std::string::npos) type.erase(msg, 4);
  return type;
}

const std::map<std::string, Fields>& expected_definitions() {
  static const std::map<std::string, Fields> kDefinitions = {
      {"sensor_msgs/Imu",
       {{"std_msgs/Header", "header"},
        {"geometry_msgs/Quaternion", "orientation"},
        {"float64[9]", "orientation_covariance"},
        {"geometry_msgs/Vector3", "angular_velocity"},
        {"float64[9]", "angular_velocity_covariance"},
        {"geometry_msgs/Vector3", "linear_acceleration"},
        {"float64[9]", "linear_acceleration_covariance"}}},
      {"sensor_msgs/Temperature", {{"std_msgs/Header", "header"}, {"float64", "temperature"}, {"float64", "variance"}}},
      {"std_msgs/Header", {{"builtin_interfaces/Time", "stamp"}, {"string", "frame_id"}}},
      {"builtin_interfaces/Time", {{"int32", "sec"}, {"uint32", "nanosec"}}},
      {"geometry_msgs/Quaternion", {{"float64", "x"}, {"float64", "y"}, {"float64", "z"}, {"float64", "w"}}},
      {"geometry_msgs/Vector3", {{"float64", "x"}, {"float64", "y"}, {"float64", "z"}}},
  };
  return kDefinitions;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Each section of a ros2msg text: "" for the main definition, then "pkg/Name" for each MSG: block.
std::map<std::string, Fields> parse_sections(const std::string& text) {
  std::map<std::string, Fields> sections;
  std::string section;
  sections[section];
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("===", 0) == 0) continue;
    line = trimmed(line.substr(0, line.find('#')));
    if (line.rfind("MSG:", 0) == 0) {
      section = normalized(trimmed(line.substr(4)));
      sections[section];
      continue;
    }
    std::istringstream words(line);
    std::string type, name, third;
    if (!(words >> type >> name)) continue;
    words >> third;
    if (name.find('=') != std::string::npos || third.rfind('=', 0) == 0) continue;  // a constant
    sections[section].emplace_back(normalized(type), name);
  }
  return sections;
}

std::string field_text(const std::pair<std::string, std::string>& f) {
  return mcap::printable(f.first + " " + f.second);
}

std::string compare(const std::string& name, const Fields& found, const Fields& expected) {
  for (std::size_t i = 0; i < std::max(found.size(), expected.size()); ++i) {
    if (i < found.size() && i < expected.size() && found[i] == expected[i]) continue;
    return "its definition of " + name + " differs from ROS 2's at field " + std::to_string(i + 1) + ": " +
           (i < found.size() ? "'" + field_text(found[i]) + "'" : "nothing") + " where " +
           (i < expected.size() ? "'" + field_text(expected[i]) + "'" : "nothing") + " was expected";
  }
  return {};
}

std::string check_ros2msg(const std::string& text, MessageType type) {
  const std::map<std::string, Fields> sections = parse_sections(text);
  const auto& expected = expected_definitions();
  const std::string main = normalized(type_name(type));
  if (std::string why = compare(type_name(type), sections.at(""), expected.at(main)); !why.empty()) return why;
  for (const auto& [name, fields] : sections) {
    const auto e = expected.find(name);
    if (name.empty() || e == expected.end()) continue;
    if (std::string why = compare(name, fields, e->second); !why.empty()) return why;
  }
  return {};
}

// An IDL definition (ros2idl) is not parsed: its struct and field names are looked for.
std::string check_ros2idl(const std::string& text, MessageType type) {
  const std::string main = normalized(type_name(type));
  const std::string leaf = main.substr(main.find('/') + 1);
  if (text.find("struct " + leaf) == std::string::npos) return "its IDL definition holds no 'struct " + leaf + "'";
  for (const auto& [field_type, field_name] : expected_definitions().at(main)) {
    if (text.find(field_name) == std::string::npos)
      return "its IDL definition of " + std::string(type_name(type)) + " has no field '" + field_name + "'";
  }
  return {};
}

}  // namespace

const char* type_name(MessageType type) {
  return type == MessageType::kImu ? "sensor_msgs/msg/Imu" : "sensor_msgs/msg/Temperature";
}

bool names_type(const Topic& topic, MessageType type) { return normalized(topic.type) == normalized(type_name(type)); }

std::string check_topic(const Topic& topic, MessageType type) {
  using mcap::printable;  // names from the file, fit for a terminal
  const std::string where = "topic '" + printable(topic.name) + "' ";
  if (!names_type(topic, type))
    return where + "carries " + (topic.type.empty() ? "messages of no declared type" : printable(topic.type)) +
           ", not " + type_name(type);
  if (topic.encoding != "cdr")
    return where + "holds '" + printable(topic.encoding) + "'-encoded messages; inswb reads ROS 2's CDR";
  std::string why;
  if (topic.schema_encoding == "ros2msg")
    why = check_ros2msg(topic.schema, type);
  else if (topic.schema_encoding == "ros2idl")
    why = check_ros2idl(topic.schema, type);
  else if (!topic.schema_encoding.empty() || !topic.schema.empty())
    why = "its definition is in '" + printable(topic.schema_encoding) + "', not ROS 2's ros2msg or ros2idl";
  return why.empty() ? why : where + why;
}

}  // namespace inswb::detail::ros2
