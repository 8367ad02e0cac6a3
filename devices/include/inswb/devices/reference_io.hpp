#pragma once
// The reference attitude CSV (DESIGN "Reference CSV"): `t,roll,pitch,yaw` in seconds and degrees,
// '#' comments; a single row is a constant reference.
#include <filesystem>
#include <inswb/devices/frames.hpp>
#include <string>
#include <vector>

namespace inswb {

struct ReferenceAttitude {
  std::vector<double> t_s;         // strictly increasing
  std::vector<EulerZyx> euler_nb;  // radians
  std::string source;              // the file, for messages
};

/// InputError "file:line:column: reason" for a bad header, a non-number, time not increasing.
ReferenceAttitude read_reference_attitude(const std::filesystem::path& path);

}  // namespace inswb
