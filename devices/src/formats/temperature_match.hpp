#pragma once
// Private: a temperature topic's readings put on the samples of a log, by time.
#include <cstdint>
#include <inswb/devices/imu_log.hpp>
#include <string>
#include <vector>

namespace inswb::detail {

struct TemperatureReading {
  std::int64_t t_ns = 0;
  double degC = 0.0;
};

/// Fills log.temp_degC: each sample gets the temperature interpolated linearly in time between
/// the readings around it (a thermometer is read far slower than the IMU, and temperature changes
/// slowly); samples before the first or after the last reading take that reading. Returns a note
/// when that held value spans more than two reading intervals, or when there is no reading at all
/// (then temp_degC stays empty), and when the readings' stamps go backwards (they are sorted).
std::string match_temperature(ImuLog& log, std::vector<TemperatureReading>& readings, const std::string& topic);

}  // namespace inswb::detail
