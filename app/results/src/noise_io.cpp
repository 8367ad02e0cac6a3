#include <cmath>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/noise_io.hpp>
#include <inswb/devices/error.hpp>
#include <nlohmann/json.hpp>

namespace inswb::app {
namespace {

align::MeasuredTerm measured(const NoiseTermRecord& t) { return {t.value, t.hi, t.identifiable}; }

}  // namespace

align::MeasuredNoise load_noise_file(const std::string& path) {
  const NoiseRecord record = load_noise(path);
  align::MeasuredNoise n;
  for (const Triad triad : {Triad::kGyro, Triad::kAccel})
    for (const char* axis : {"_x", "_y", "_z"}) {
      const std::string key = std::string(triad == Triad::kGyro ? "gyro" : "accel") + axis;
      for (const NoiseAxisRecord& a : record.axes)
        if (a.axis == key) n.axes.push_back({triad, measured(a.white), measured(a.bias_instability)});
    }
  return n;
}

}  // namespace inswb::app
