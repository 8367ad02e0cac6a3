#pragma once
// Machine output: JSON beside the types (nlohmann), the provenance block every result carries,
// and atomic writing.
#include <filesystem>
#include <inswb/app/digest.hpp>
#include <inswb/devices/inspect.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace inswb::app {

const char* version();
/// The time now as ISO 8601 UTC to the second (2026-12-24T18:00:00Z).
std::string now_iso();
/// [x, y, z] and [[row], [row], [row]]: how every result file writes vectors and matrices.
nlohmann::json json_vec(const Eigen::Vector3d& v);
nlohmann::json json_mat(const Eigen::Matrix3d& m);
/// {"inswb_version", "command", "inputs": [{"path", "sha256"}], "options": ...}; `digests` holds
/// hashes already computed (a BackgroundDigest's), the others are computed here.
nlohmann::json provenance(const std::string& command, const std::vector<std::filesystem::path>& inputs,
                          const nlohmann::json& options,
                          const std::map<std::filesystem::path, std::string>& digests = {});
/// The provenance as '#' comment lines for the plain result files (CSV, YAML): "# inswb VERSION
/// TITLE" and one "# input PATH sha256 HEX" per input.
std::string provenance_comment_lines(const nlohmann::json& provenance, const std::string& title);

nlohmann::json to_json(const InspectReport& report, const ImuLog& log);
/// What truth.json says of the simulation besides its configuration: the scenario's kind and the
/// log file it was written to.
struct TruthLabels {
  std::string kind;  // static | multi_position | table
  std::string file;  // relative to the output folder
  LogFormat format = LogFormat::kCsv;
};
nlohmann::json truth_json(const SimulationConfig& config, const TruthLabels& labels, const Simulation& sim);

/// A JSON input file parsed; InputError naming the file for a folder, an unreadable file, bad
/// syntax or a number out of range.
nlohmann::json read_json_file(const std::filesystem::path& path);
/// Pretty JSON; text that is not UTF-8 (a file name from a foreign file system) is replaced by U+FFFD.
std::string dump_json(const nlohmann::json& j);
/// The same text written straight to `out`: no string of the whole document (a history of
/// 20 000 sessions is hundreds of MB of JSON).
/// `current_indent`: the spaces already before the value, for a value inside a larger document.
void dump_json(std::ostream& out, const nlohmann::json& j, unsigned current_indent = 0);
/// Pretty JSON to a temporary file, renamed into place.
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

}  // namespace inswb::app
