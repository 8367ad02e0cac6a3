#pragma once
// Private: the result files of a folder (DESIGN "Command line and files"), read as they are.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::report::detail {

/// A result CSV: '#' provenance lines, a header, numbers; an empty field is NaN.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
  bool has(const std::string& name) const;
  const std::vector<double>& col(const std::string& name) const;  // throws std::out_of_range
};
/// InputError "file:line: reason" for a malformed file.
Csv read_csv(const std::filesystem::path& path);

struct Results {
  std::filesystem::path dir;
  std::optional<nlohmann::json> noise, accel, gyro, alignment, inspect;
  std::optional<nlohmann::json> history;  // history.json: the unit's sessions (inswb run)
  std::optional<Csv> allan, alignment_csv, preprocessing;
  std::vector<std::filesystem::path> files;  // the result files read
};
/// The result files of `dir`, each checked for the shape the report reads (InputError naming the
/// file and the key) before anything is rendered.
Results load_results(const std::filesystem::path& dir);
/// InputError "file: 'key' reason" for a result of another shape than inswb writes.
void validate_results(const Results& r);

}  // namespace inswb::report::detail
