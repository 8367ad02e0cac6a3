#pragma once
// Readers of the Allan reference files in shared/data/allan (one value per line, '#' comments;
// Stable32 tables as CSV), for the tests.
#include <filesystem>
#include <string>
#include <vector>

namespace inswb::testsupport {

std::vector<double> read_values(const std::filesystem::path& path);  // .gz read through zlib

struct Stable32Row {
  std::size_t af = 0;
  double tau_s = 0.0;
  std::size_t n = 0;
  int alpha = 0;
  double sigma_min = 0.0, sigma = 0.0, sigma_max = 0.0;
};
std::vector<Stable32Row> read_stable32(const std::filesystem::path& path);

}  // namespace inswb::testsupport
