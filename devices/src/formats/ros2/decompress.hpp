#pragma once
// Private: the decompressions the ROS 2 storages meet (MCAP chunks, rosbag2's zstd files and
// messages), on Debian's liblz4 (frame API) and libzstd, with the output bounded.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace inswb::detail::ros2 {

enum class Compression { kNone, kLz4, kZstd };

/// Decompresses `in` (lz4: one or more LZ4 frames, the frame format; zstd: one or more zstd frames,
/// streamed, so frames without a content size work) into `out` (resized to the result). Refuses
/// (InputError(file, 0, 0, where + ": " + why)) corrupt data, output beyond `max_bytes`, and, when
/// `expected_bytes` is given, any other output size.
void decompress(Compression c, std::string_view in, std::optional<std::uint64_t> expected_bytes,
                std::uint64_t max_bytes, std::string& out, const std::filesystem::path& file, const std::string& where);

}  // namespace inswb::detail::ros2
