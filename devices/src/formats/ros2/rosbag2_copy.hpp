#pragma once
// Private: a FILE-compressed rosbag2 file decompressed into a temporary file for SQLite or
// open_mcap to read.
#include <filesystem>

namespace inswb::detail::ros2 {

/// A FILE-compressed bag file (rosbag2_compression's zstd, RFC 8878) decompressed into the
/// temporary folder (TMPDIR), for SQLite or open_mcap to read as a file; removed with the object,
/// with what SQLite may add beside it. InputError naming `compressed` when it is corrupt, cut
/// short, over 64 GiB decompressed, or would leave TMPDIR less than 1 GiB free; Cancelled on
/// Ctrl-C (looked at every few MiB). Nothing is left behind when the constructor throws.
class Rosbag2Copy {
 public:
  explicit Rosbag2Copy(const std::filesystem::path& compressed);
  ~Rosbag2Copy();
  Rosbag2Copy(const Rosbag2Copy&) = delete;
  Rosbag2Copy& operator=(const Rosbag2Copy&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace inswb::detail::ros2
