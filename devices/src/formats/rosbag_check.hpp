#pragma once
// Private: the structural check a ROS bag passes before rosbag_storage reads it.
#include <filesystem>

namespace inswb::detail {

/// rosbag_storage trusts every length and offset it reads from a bag: a cut or corrupted file makes
/// it allocate gigabytes or read outside its buffers (found by fuzzing). This walks the bag format
/// 2.0 records (wiki.ros.org/Bags/Format/2.0) without interpreting messages: the framing of every
/// record, each chunk's compression and announced size (decompressed with bz2/roslz4 and its
/// records walked), every index entry landing on a message record of its chunk, every chunk-info
/// record pointing at a chunk. InputError naming the record otherwise; the reading stays rosbag's.
void check_bag_structure(const std::filesystem::path& path);

}  // namespace inswb::detail
