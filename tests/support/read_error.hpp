#pragma once
// The message of the InputError a read gives, for the reader tests.
#include <filesystem>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <string>

namespace inswb::testsupport {

/// The InputError's text of read_imu_log(p, o), or "no error".
inline std::string read_error(const std::filesystem::path& p, const ReadOptions& o = {}) {
  try {
    read_imu_log(p, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace inswb::testsupport
