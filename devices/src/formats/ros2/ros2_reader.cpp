// ROS 2 bags (MCAP files, rosbag2 sqlite3 bags) as logs: one sensor_msgs/msg/Imu topic, its
// header.stamp as the time, REP-103 body axes (x forward, y left, z up) mapped to FRD as for ROS
// 1 bags; a sensor_msgs/msg/Temperature topic, when named, as the log's temperature.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/devices/error.hpp>
#include <string>
#include <vector>

#include "../temperature_match.hpp"
#include "../text_readers.hpp"
#include "../text_scan.hpp"
#include "cdr.hpp"
#include "mcap_records.hpp"
#include "message_source.hpp"

namespace inswb::detail {
namespace {

using ros2::MessageSource;
using ros2::MessageType;
using ros2::Topic;

constexpr double kAbsoluteZeroDegC = -273.15;

// Names from the file, fit for a terminal (ROS 2 names are ASCII; anything else is escaped).
std::string shown(const std::string& name) { return ros2::mcap::printable(name); }

std::string topic_list(const std::vector<Topic>& topics, const std::vector<std::size_t>& which) {
  std::string s;
  for (const std::size_t i : which)
    s += (s.empty() ? "" : ", ") + shown(topics[i].name) + " (" + shown(topics[i].type) + ")";
  return s.empty() ? "none" : s;
}

// The bytes of a bag file, or of the files of a bag folder.
std::uint64_t stored_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) {
    const auto n = std::filesystem::file_size(path, ec);
    return ec ? 0 : n;
  }
  std::uint64_t total = 0;
  for (auto it = std::filesystem::directory_iterator(path, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const auto n = it->is_regular_file(ec) ? it->file_size(ec) : 0;
    if (!ec) total += n;
  }
  return total;
}

std::vector<std::size_t> all_of(const std::vector<Topic>& topics) {
  std::vector<std::size_t> all(topics.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

// The topic named (checked to carry `type`), or the bag's only topic of that type.
std::size_t pick_topic(const std::filesystem::path& path, const std::vector<Topic>& topics, const std::string& name,
                       MessageType type, const char* flag) {
  std::vector<std::size_t> of_type;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    if (!name.empty() && topics[i].name == name) {
      if (std::string why = ros2::check_topic(topics[i], type); !why.empty()) fail(path, 0, 0, why);
      return i;
    }
    if (ros2::names_type(topics[i], type)) of_type.push_back(i);
  }
  if (!name.empty())
    fail(path, 0, 0, "the bag has no topic '" + shown(name) + "'; its topics: " + topic_list(topics, all_of(topics)));
  if (of_type.empty())
    fail(path, 0, 0,
         std::string("the bag holds no ") + ros2::type_name(type) +
             " topic; its topics: " + topic_list(topics, all_of(topics)));
  if (of_type.size() > 1)
    fail(path, 0, 0,
         std::string("the bag holds several ") + ros2::type_name(type) + " topics: give " + flag + ", one of " +
             topic_list(topics, of_type));
  if (std::string why = ros2::check_topic(topics[of_type.front()], type); !why.empty()) fail(path, 0, 0, why);
  return of_type.front();
}

// The lag of the stamps behind the log time [s], kept as float: 4 bytes a sample.
// The lags are kept relative to the first one (`first_s`): as floats of the lag itself, a stamp on
// another clock (time since boot: a lag of 1.7e9 s) would leave them a resolution of minutes.
StampLag lag_summary(std::vector<float>& lag_s, double first_s) {
  StampLag s;
  s.samples = lag_s.size();
  const auto at = [&](double q) {
    auto k = lag_s.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(lag_s.size() - 1));
    std::nth_element(lag_s.begin(), k, lag_s.end());
    return static_cast<double>(*k);
  };
  s.min_s = first_s + *std::min_element(lag_s.begin(), lag_s.end());
  s.max_s = first_s + *std::max_element(lag_s.begin(), lag_s.end());
  s.median_s = first_s + at(0.5);
  s.p99_s = first_s + at(0.99);
  return s;
}

class Ros2Reading {
 public:
  Ros2Reading(const std::filesystem::path& path, MessageSource& source, ReadResult& out)
      : path_(path), source_(source), out_(out) {}

  void run(std::size_t imu, std::optional<std::size_t> temp) {
    imu_ = imu;
    std::array<bool, kChannelCount> present;
    present.fill(true);
    LogBuilder builder(out_, present, reservation(source_.topics()[imu].message_count));
    builder_ = &builder;
    std::vector<std::size_t> wanted{imu};
    if (temp) wanted.push_back(*temp);
    source_.read(wanted, [this](const ros2::Message& m) { visit(m); });
    builder_ = nullptr;
  }

  bool used_log_time() const { return log_time_; }
  std::vector<float>& lags() { return lag_s_; }
  double first_lag_s() const { return static_cast<double>(first_lag_ns_) * 1e-9; }
  bool lag_overflowed() const { return lag_overflow_; }
  std::vector<TemperatureReading>& temperatures() { return temps_; }

 private:
  void visit(const ros2::Message& m) {
    if (m.topic != imu_) return visit_temperature(m);
    ros2::ImuMessage imu;
    if (const char* why = ros2::decode(m.data, imu)) bad(m, why, ros2::MessageType::kImu);
    ++number_;
    if (number_ == 1 && imu.stamp.is_zero()) log_time_ = true;
    const std::int64_t t_ns = log_time_ ? m.log_time_ns : imu.stamp.ns();
    if (!log_time_) add_lag(m.log_time_ns, t_ns);
    const double values[kChannelCount] = {imu.angular_velocity[0],    imu.angular_velocity[1],
                                          imu.angular_velocity[2],    imu.linear_acceleration[0],
                                          imu.linear_acceleration[1], imu.linear_acceleration[2]};
    const long columns[kChannelCount] = {};
    builder_->add(number_, t_ns, 0, values, columns);
  }

  // Stamps and log times are any int64 a file holds: their difference is taken only when it fits.
  void add_lag(std::int64_t log_time_ns, std::int64_t t_ns) {
    std::int64_t lag_ns = 0;
    if (lag_overflow_ || __builtin_sub_overflow(log_time_ns, t_ns, &lag_ns)) {
      lag_overflow_ = true;
      return;
    }
    if (lag_s_.empty()) first_lag_ns_ = lag_ns;
    std::int64_t relative_ns = 0;
    if (__builtin_sub_overflow(lag_ns, first_lag_ns_, &relative_ns)) {
      lag_overflow_ = true;
      return;
    }
    lag_s_.push_back(static_cast<float>(static_cast<double>(relative_ns) * 1e-9));
  }

  // The message count a storage states is a hint from the file: no more is reserved than the
  // stored bytes could hold (an Imu message takes 312 bytes of CDR; 16 leaves room for any
  // compression), so that a count of 2^64 costs nothing.
  std::size_t reservation(std::uint64_t count) const {
    constexpr std::uint64_t kMinStoredBytes = 16;
    return static_cast<std::size_t>(std::min<std::uint64_t>(count, stored_bytes(path_) / kMinStoredBytes));
  }

  void visit_temperature(const ros2::Message& m) {
    ros2::TemperatureMessage temp;
    if (const char* why = ros2::decode(m.data, temp)) bad(m, why, ros2::MessageType::kTemperature);
    if (!std::isfinite(temp.temperature_degC) || temp.temperature_degC < kAbsoluteZeroDegC)
      fail(path_, 0, 0,
           source_.where(m) + ": topic '" + shown(source_.topics()[m.topic].name) + "': temperature " +
               std::to_string(temp.temperature_degC) + " degC is not a temperature (NaN, infinite or below -273.15)");
    temps_.push_back({temp.stamp.is_zero() ? m.log_time_ns : temp.stamp.ns(), temp.temperature_degC});
  }

  [[noreturn]] void bad(const ros2::Message& m, const char* why, MessageType type) const {
    fail(path_, 0, 0,
         source_.where(m) + ": topic '" + shown(source_.topics()[m.topic].name) +
             "': " + std::to_string(m.data.size()) + " bytes that are not a " + ros2::type_name(type) + ": " + why);
  }

  const std::filesystem::path& path_;
  MessageSource& source_;
  ReadResult& out_;
  LogBuilder* builder_ = nullptr;
  std::size_t imu_ = 0;
  long number_ = 0;
  bool log_time_ = false;
  bool lag_overflow_ = false;
  std::int64_t first_lag_ns_ = 0;
  std::vector<float> lag_s_;
  std::vector<TemperatureReading> temps_;
};

// The stamp lag, and what it says about the stamps' clock.
void report_lag(Ros2Reading& reading, const std::string& topic, ImuLog& log) {
  if (reading.lag_overflowed()) {
    log.notes.push_back("topic '" + shown(topic) +
                        "': header.stamp and the log time lie too far apart to compare (beyond 292 years)");
    return;
  }
  if (reading.lags().empty()) return;
  log.stamp_lag = lag_summary(reading.lags(), reading.first_lag_s());
  constexpr double kDayS = 86400.0;
  if (std::abs(log.stamp_lag->median_s) > kDayS) {
    char text[200];
    std::snprintf(text, sizeof text, "%.6g days", log.stamp_lag->median_s / kDayS);
    log.notes.push_back("topic '" + shown(topic) + "': header.stamp lies " + text +
                        " from the bag's log time: the driver stamps on another clock (time since boot?); the "
                        "samples keep their stamps");
  }
}

std::unique_ptr<MessageSource> open_source(const std::filesystem::path& path, LogFormat format) {
  return format == LogFormat::kMcap ? ros2::open_mcap(path) : ros2::open_rosbag2(path);
}

}  // namespace

void read_ros2(const std::filesystem::path& path, const ReadOptions& options, ReadResult& out) {
  if (options.gyro_unit || options.accel_unit)
    fail(path, 0, 0, "sensor_msgs/msg/Imu is in rad/s and m/s^2 by definition: drop --gyro-unit/--accel-unit");
  if (options.rate_hz) fail(path, 0, 0, "a ROS 2 bag carries its own time stamps: drop --rate");
  out.log.source = path.string();
  out.log.time_base = TimeBase::kUnix;
  const std::unique_ptr<MessageSource> source = open_source(path, out.format);
  const std::vector<Topic>& topics = source->topics();
  const std::size_t imu = pick_topic(path, topics, options.topic, MessageType::kImu, "--topic");
  std::optional<std::size_t> temp;
  if (!options.temp_topic.empty())
    temp = pick_topic(path, topics, options.temp_topic, MessageType::kTemperature, "--temp-topic");
  out.log.device = "ROS 2 topic " + shown(topics[imu].name);
  Ros2Reading reading(path, *source, out);
  reading.run(imu, temp);
  for (std::string& note : source->notes()) out.log.notes.push_back(std::move(note));
  if (reading.used_log_time())
    out.log.notes.push_back("topic '" + shown(topics[imu].name) +
                            "': header.stamp is zero, so the bag's log times are used; they carry the recorder's "
                            "delay and jitter");
  report_lag(reading, topics[imu].name, out.log);
  if (temp) {
    if (std::string note = match_temperature(out.log, reading.temperatures(), topics[*temp].name); !note.empty())
      out.log.notes.push_back(note);
  }
  if (out.log.size() == 0) return;
  finish_rep103_log(out, options);
}

}  // namespace inswb::detail
