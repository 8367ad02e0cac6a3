#include "reference_data.hpp"

#include <zlib.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace inswb::testsupport {

std::vector<double> read_values(const std::filesystem::path& path) {
  std::vector<double> v;
  gzFile f = gzopen(path.c_str(), "rb");  // reads plain files too
  if (!f) throw std::runtime_error("cannot open " + path.string());
  char line[4096];
  while (gzgets(f, line, sizeof line)) {
    std::string s(line);
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos || s[b] == '#') continue;
    v.push_back(std::stod(s.substr(b)));
  }
  gzclose(f);
  return v;
}

std::vector<Stable32Row> read_stable32(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::vector<Stable32Row> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string f[7];
    for (auto& x : f) std::getline(ss, x, ',');
    rows.push_back({std::stoul(f[0]), std::stod(f[1]), std::stoul(f[2]), std::stoi(f[3]), std::stod(f[4]),
                    std::stod(f[5]), std::stod(f[6])});
  }
  return rows;
}

}  // namespace inswb::testsupport
