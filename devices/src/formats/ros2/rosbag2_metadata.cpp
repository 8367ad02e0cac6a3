// metadata.yaml as rosbag2_storage writes it (its yaml.hpp, BagMetadata): the fields read are
// those of every version from 4 (Foxy) on; later versions only add fields (files 5,
// custom_data 6, type_description_hash 7, ros_distro 8, offered_qos_profiles as a sequence 9).
// Then the files it lists, found in the folder.
#include "rosbag2_metadata.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <string_view>
#include <unordered_map>

namespace inswb::detail::ros2 {
namespace {

namespace fs = std::filesystem;

constexpr int kOldestVersion = 4;  // Foxy; before it, relative_file_paths began with the folder's name
constexpr int kNewestVersion = 9;  // Jazzy
// The largest metadata.yaml read: a bag of 10 000 topics and 10 000 files is about 5 MB.
constexpr std::uintmax_t kMaxMetadataBytes = 64ull << 20;
constexpr const char* kRoot = "rosbag2_bagfile_information";

[[noreturn]] void refuse(const fs::path& file, const std::string& why) { throw InputError(file.string(), 0, 0, why); }

class Fields {
 public:
  explicit Fields(const std::filesystem::path& file) : file_(file.string()) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& why) const {
    // A key that is absent gives an invalid node, whose Mark() would throw.
    const YAML::Mark m = at.IsDefined() ? at.Mark() : YAML::Mark::null_mark();
    throw InputError(file_, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, why);
  }

  YAML::Node child(const YAML::Node& map, const char* key, const std::string& where) const {
    if (!map.IsMap()) fail(map, "'" + where + "' must be a mapping");
    const YAML::Node n = map[key];
    if (!n) fail(map, "missing key '" + where + "." + key + "'");
    return n;
  }

  /// A scalar as text; a null (`key:` or `~`) reads as "".
  std::string text(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = child(map, key, where);
    if (n.IsNull()) return "";
    if (!n.IsScalar()) fail(n, "'" + where + "." + key + "' must be a single value");
    return n.Scalar();
  }

  std::uint64_t count(const YAML::Node& map, const char* key, const std::string& where) const {
    const std::string s = text(map, key, where);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      fail(map[key], "'" + where + "." + key + "' must be a whole number >= 0, not '" + s + "'");
    return v;
  }

  YAML::Node sequence(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = child(map, key, where);
    if (!n.IsSequence()) fail(n, "'" + where + "." + key + "' must be a list");
    return n;
  }

 private:
  std::string file_;
};

YAML::Node load(const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path.string(), 0, 0, "cannot read: " + ec.message());
  if (bytes > kMaxMetadataBytes)
    throw InputError(path.string(), 0, 0,
                     std::to_string(bytes) + " bytes: more than the 64 MiB a rosbag2 metadata.yaml may take");
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(bytes), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size())))
    throw InputError(path.string(), 0, 0, "cannot read the file");
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path.string(), e.mark.line + 1, e.mark.column + 1, "YAML syntax: " + e.msg);
  }
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

// rosbag2_compression: compression_mode NONE, FILE or MESSAGE (written in capitals, read in any
// case); compression_format names the compressor plugin, and rosbag2 ships zstd alone.
Rosbag2Compression compression_of(const Fields& f, const YAML::Node& info) {
  const auto optional_text = [&](const char* key) { return info[key] ? f.text(info, key, kRoot) : std::string(); };
  const std::string mode = upper(optional_text("compression_mode"));
  if (mode.empty() || mode == "NONE") return Rosbag2Compression::kNone;
  const std::string format = optional_text("compression_format");
  if (mode != "FILE" && mode != "MESSAGE")
    f.fail(info["compression_mode"], "compression_mode '" + mode + "' is none of NONE, FILE, MESSAGE");
  if (format.empty()) f.fail(info["compression_format"], "compression_mode " + mode + " without a compression_format");
  if (format != "zstd")
    f.fail(info["compression_format"],
           "compression format '" + format + "' is not read (rosbag2 compresses with zstd, which inswb reads)");
  return mode == "FILE" ? Rosbag2Compression::kFile : Rosbag2Compression::kMessage;
}

Rosbag2TopicInfo topic_of(const Fields& f, const YAML::Node& entry, const std::string& where) {
  const YAML::Node meta = f.child(entry, "topic_metadata", where);
  const std::string at = where + ".topic_metadata";
  Rosbag2TopicInfo t;
  t.name = f.text(meta, "name", at);
  t.type = f.text(meta, "type", at);
  t.serialization_format = f.text(meta, "serialization_format", at);
  t.message_count = f.count(entry, "message_count", where);
  if (t.name.empty()) f.fail(meta, "'" + at + ".name' is empty");
  return t;
}

int version_of(const Fields& f, const YAML::Node& info, std::vector<std::string>& notes) {
  const std::uint64_t v = f.count(info, "version", kRoot);
  if (v < kOldestVersion)
    f.fail(info["version"], "metadata version " + std::to_string(v) +
                                " (before Foxy) is not read: inswb reads rosbag2 bags of metadata versions 4 to 9");
  if (v > kNewestVersion) {
    if (v > 1000) f.fail(info["version"], "metadata version " + std::to_string(v) + " is not a rosbag2 version");
    notes.push_back("metadata.yaml version " + std::to_string(v) + " is newer than the " +
                    std::to_string(kNewestVersion) + " inswb knows: read by the fields of version " +
                    std::to_string(kNewestVersion));
  }
  return static_cast<int>(v);
}

// rosbag2 lists a bag's files relative to its folder (rosbag2_storage's yaml.hpp, version 4 on):
// an absolute path, or one that climbs out of the folder, names no file of the bag (a crafted
// metadata.yaml could otherwise open /etc/passwd). A symlink inside the folder is the user's own.
// A file listed twice (or through a YAML alias) would be read twice, its times going backwards.
void check_listed(const Fields& f, const YAML::Node& entry, std::unordered_map<std::string, int>& line_of) {
  const std::string& listed = entry.Scalar();
  const fs::path normal = fs::path(listed).lexically_normal();
  if (normal.has_root_path())
    f.fail(entry, "'" + listed + "' is an absolute path: rosbag2 lists a bag's files relative to its folder");
  if (!normal.empty() && *normal.begin() == "..") f.fail(entry, "'" + listed + "' lies outside the bag folder");
  const int line = entry.Mark().line + 1;  // an alias's is its anchor's
  const auto [first, is_new] = line_of.emplace(normal.string(), line);
  if (!is_new)
    f.fail(entry, listed + " is listed twice in metadata.yaml" +
                      (first->second != line ? " (first at line " + std::to_string(first->second) + ")" : ""));
}

std::string kind_of(fs::file_type t) {
  if (t == fs::file_type::directory) return "a folder";
  if (t == fs::file_type::fifo) return "a FIFO";
  if (t == fs::file_type::character || t == fs::file_type::block) return "a device";
  return t == fs::file_type::socket ? "a socket" : "not a file";
}

}  // namespace

Rosbag2Metadata read_rosbag2_metadata(const std::filesystem::path& metadata_yaml) {
  const YAML::Node doc = load(metadata_yaml);
  const Fields f(metadata_yaml);
  if (!doc.IsMap() || !doc[kRoot])
    f.fail(doc, std::string("not a rosbag2 metadata.yaml: no '") + kRoot + "' mapping at the top");
  const YAML::Node info = doc[kRoot];
  if (!info.IsMap()) f.fail(info, std::string("'") + kRoot + "' must be a mapping");
  Rosbag2Metadata m;
  m.version = version_of(f, info, m.notes);
  m.storage_identifier = f.text(info, "storage_identifier", kRoot);
  if (m.storage_identifier != "sqlite3" && m.storage_identifier != "mcap")
    f.fail(info["storage_identifier"],
           "storage '" + m.storage_identifier + "' is not read (inswb reads rosbag2's sqlite3 and mcap storages)");
  m.compression = compression_of(f, info);
  const YAML::Node files = f.sequence(info, "relative_file_paths", kRoot);
  std::unordered_map<std::string, int> line_of;  // normalized path -> its line, for a file listed twice
  for (std::size_t k = 0; k < files.size(); ++k) {
    const YAML::Node p = files[k];
    if (!p.IsScalar() || p.Scalar().empty())
      f.fail(p, std::string("'") + kRoot + ".relative_file_paths[" + std::to_string(k) + "]' must be a file name");
    check_listed(f, p, line_of);
    m.relative_file_paths.push_back(p.Scalar());
  }
  if (m.relative_file_paths.empty()) f.fail(files, "the bag lists no file (relative_file_paths is empty)");
  const YAML::Node topics = f.sequence(info, "topics_with_message_count", kRoot);
  for (std::size_t k = 0; k < topics.size(); ++k)
    m.topics.push_back(
        topic_of(f, topics[k], std::string(kRoot) + ".topics_with_message_count[" + std::to_string(k) + "]"));
  return m;
}

std::vector<Rosbag2File> rosbag2_files(const Rosbag2Metadata& meta, const fs::path& folder,
                                       const fs::path& metadata_yaml) {
  std::vector<Rosbag2File> files;
  std::unordered_map<std::string, std::string> listed_as;  // the file's canonical path -> as listed first
  for (const std::string& listed : meta.relative_file_paths) {
    fs::path path = folder / listed;
    std::error_code ec;
    // rosbag2 lists a FILE-compressed file by its compressed name; one listed by its plain name is
    // found too.
    if (!fs::exists(path, ec) && meta.compression == Rosbag2Compression::kFile &&
        fs::exists(path.string() + ".zstd", ec))
      path += ".zstd";
    const fs::file_status st = fs::status(path, ec);  // through symlinks: the folder's may point anywhere
    if (st.type() == fs::file_type::not_found) refuse(path, "listed in " + metadata_yaml.string() + " but missing");
    if (ec) refuse(path, "listed in " + metadata_yaml.string() + " but cannot be looked at: " + ec.message());
    if (!fs::is_regular_file(st))
      refuse(path, "listed in " + metadata_yaml.string() + " but is not a regular file (" + kind_of(st.type()) + ")");
    const fs::path real = fs::canonical(path, ec);
    const auto [first, is_new] = listed_as.emplace((ec ? path : real).string(), listed);
    if (!is_new)
      refuse(metadata_yaml, listed + " is listed twice in metadata.yaml: it is the file " + first->second + " names");
    files.push_back({listed, std::move(path)});
  }
  return files;
}

}  // namespace inswb::detail::ros2
