#pragma once
// Private: a rosbag2 bag folder's metadata.yaml (rosbag2_storage's BagMetadata, versions 4 to 9),
// read for what the storage reader needs: the storage, the files in order, the topics and their
// counts, the compression; the listed files found in the bag folder.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace inswb::detail::ros2 {

/// compression_mode with compression_format zstd (the only format rosbag2 ships).
enum class Rosbag2Compression {
  kNone,
  kFile,     // every file of the bag is one zstd stream, listed as "<name>.zstd"
  kMessage,  // every message's data is one zstd frame
};

struct Rosbag2TopicInfo {
  std::string name;                  // "/imu"
  std::string type;                  // "sensor_msgs/msg/Imu"
  std::string serialization_format;  // "cdr"
  std::uint64_t message_count = 0;   // over the whole bag
};

struct Rosbag2Metadata {
  int version = 0;
  std::string storage_identifier;                // "sqlite3" or "mcap": others are refused
  std::vector<std::string> relative_file_paths;  // as listed, in order
  std::vector<Rosbag2TopicInfo> topics;
  Rosbag2Compression compression = Rosbag2Compression::kNone;
  std::vector<std::string> notes;  // what was assumed (a version newer than this reader knows)
};

/// One file of the bag, found.
struct Rosbag2File {
  std::string listed;          // as in relative_file_paths: "bag_0.db3"
  std::filesystem::path path;  // in the bag folder (a FILE bag's plain name may find "<name>.zstd")
};

/// Reads and checks `metadata_yaml`. InputError(metadata_yaml, line, column, why) for bad YAML, a
/// missing or mistyped field, a storage other than sqlite3 and mcap, a compression other than
/// zstd, an empty file list, a file listed twice, a path that is absolute or leaves the folder.
Rosbag2Metadata read_rosbag2_metadata(const std::filesystem::path& metadata_yaml);

/// The files `meta` lists, found in `folder` (symlinks followed), in order. InputError when one is
/// missing, is not a regular file (a folder, a FIFO, a device), or is a file listed before it.
std::vector<Rosbag2File> rosbag2_files(const Rosbag2Metadata& meta, const std::filesystem::path& folder,
                                       const std::filesystem::path& metadata_yaml);

}  // namespace inswb::detail::ros2
