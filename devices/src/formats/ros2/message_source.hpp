#pragma once
// Private: what the ROS 2 storages share with the ROS 2 reader. A storage (MCAP, rosbag2's
// sqlite3) lists its topics and hands over the serialized messages of the topics asked for; it
// never decodes a message (CDR and the log are ros2_reader.cpp's).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace inswb::detail::ros2 {

/// The first bytes of the files a ROS 2 bag is made of.
inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};         // mcap.dev/spec §Magic
inline constexpr std::string_view kSqliteMagic{"SQLite format 3\0", 16};  // sqlite.org/fileformat.html §1.3.1
inline constexpr std::string_view kZstdMagic{"\x28\xB5\x2F\xFD", 4};      // RFC 8878 §3.1.1 (FILE compression)

struct Topic {
  std::string name;                 // "/imu"
  std::string type;                 // "sensor_msgs/msg/Imu": MCAP schema name, rosbag2 topics.type
  std::string encoding;             // the messages' serialization: "cdr"
  std::string schema_encoding;      // "ros2msg", "ros2idl"; empty when the storage holds no definition
  std::string schema;               // the message definition text; empty when none
  std::uint64_t message_count = 0;  // 0 when the storage does not say (no summary)
};

struct Message {
  std::size_t topic = 0;         // index into the storage's topics()
  std::int64_t log_time_ns = 0;  // MCAP log_time, rosbag2 messages.timestamp [ns since 1970]
  std::string_view data;         // the serialized message: valid during the callback only
  std::uint32_t file = 0;        // which file of a split bag (0 for a single file)
  std::uint64_t position = 0;    // storage's own: MCAP record offset, sqlite row id
};

/// One storage opened for reading. Errors are InputError "file: record/offset: what and why".
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  /// Every topic of the storage (a split bag's topics once each, by name).
  virtual const std::vector<Topic>& topics() const = 0;
  /// Calls `visit` for every message of the topics whose indexes are in `wanted`, in storage
  /// order (MCAP: file order, chunk by chunk; sqlite: ORDER BY timestamp, id; split bags: file by
  /// file). Memory stays at a few chunks whatever the file's size.
  virtual void read(const std::vector<std::size_t>& wanted, const std::function<void(const Message&)>& visit) = 0;
  /// Where `m` lies, for a message: "bag_0.db3: messages row 17", "chunk at byte 4096: message
  /// record at byte 312 of the chunk".
  virtual std::string where(const Message& m) const = 0;
  /// What the storage had to assume (a file cut short read by a forward scan, ...); valid after
  /// read() for notes that reading finds.
  virtual std::vector<std::string> notes() const = 0;
};

/// An MCAP file (mcap.dev/spec), chunked or not, chunks uncompressed, lz4 frames or zstd.
std::unique_ptr<MessageSource> open_mcap(const std::filesystem::path& path);
/// A rosbag2 bag: its folder (metadata.yaml, every file it lists in order, sqlite3 or mcap
/// storage), its metadata.yaml, or a single .db3.
std::unique_ptr<MessageSource> open_rosbag2(const std::filesystem::path& path);

}  // namespace inswb::detail::ros2
