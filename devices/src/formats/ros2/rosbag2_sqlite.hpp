#pragma once
// Private: one file of rosbag2's sqlite3 storage (a .db3) as a MessageSource, for the bag reader
// (rosbag2_source.cpp), which puts a bag's files together.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "message_source.hpp"

namespace inswb::detail::ros2 {

/// The longest message's data the rosbag2 reader takes, stored in a .db3 or decompressed.
constexpr std::uint64_t kMaxMessageBytes = 64ull << 20;

/// Opens the .db3 at `path` read-only. `listed` and `name`: the bag's file as listed (the file
/// InputErrors name and the name notes begin with), also when `path` is its `decompressed_copy`,
/// which is ours and opened as it is; otherwise the file is opened immutable (nothing written beside
/// it), unless a non-empty write-ahead log (an unclosed recording) is to be read too: a note in
/// `notes` says so, and whether SQLite created its -shm index beside the file. `count_messages`: the topics'
/// message_count from the messages table (a bag folder has metadata.yaml's instead).
std::unique_ptr<MessageSource> open_db3(const std::filesystem::path& path, const std::filesystem::path& listed,
                                        const std::string& name, bool decompressed_copy, bool count_messages,
                                        std::vector<std::string>& notes);

}  // namespace inswb::detail::ros2
