#include "shared_data.hpp"

#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace inswb::testsupport {

std::filesystem::path shared_data_dir() {
  if (const char* d = std::getenv("INSWB_SHARED_DATA")) return d;
  return INSWB_SHARED_DATA_DIR;
}

std::filesystem::path source_dir() { return INSWB_SOURCE_DIR; }

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("inswb_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << text;
}

}  // namespace inswb::testsupport
