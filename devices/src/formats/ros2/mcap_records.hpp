#pragma once
// Private: MCAP's record framing and the parsing of each record kind (mcap.dev/spec §Records,
// §Serialization), every length checked against the record before it is used. The file's layout
// (footer, data section, chunks' records) is mcap_file's; the reading itself (summary, topics,
// messages) is mcap_source.cpp's.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "message_source.hpp"

namespace inswb::detail::ros2::mcap {

/// mcap.dev/spec §Magic: 0x89 "MCAP" major version '0' "\r\n", at the start and at the end.
inline constexpr std::string_view kMagic = kMcapMagic;
/// opcode (1) + content length (8): mcap.dev/spec §Records.
inline constexpr std::uint64_t kRecordHeaderBytes = 9;
/// channel_id, sequence, log_time, publish_time before a Message's data (§Message).
inline constexpr std::uint64_t kMessagePrefixBytes = 2 + 4 + 8 + 8;
/// A Footer's content: summary_start, summary_offset_start, summary_crc (§Footer).
inline constexpr std::uint64_t kFooterContentBytes = 8 + 8 + 4;

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// The spec's name of a record kind ("Chunk Index"), "record 0x81" for an unknown one.
std::string op_name(std::uint8_t op);

/// Where records lie, for the messages of errors: the file, or a chunk's decompressed records.
struct Place {
  std::filesystem::path file;
  std::optional<std::uint64_t> chunk_offset;  // the Chunk record's file offset, when inside one
  std::uint64_t chunk_bytes = 0;              // the chunk's decompressed size
};

/// "Schema at byte 120", or "chunk at byte 4096: Schema record at byte 312 of its 65536
/// decompressed bytes".
std::string describe(const Place& place, std::uint8_t op, std::uint64_t offset);
/// InputError(file, 0, 0, describe(...) + ": " + why).
[[noreturn]] void refuse(const Place& place, std::uint8_t op, std::uint64_t offset, const std::string& why);

struct Record {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;  // of its opcode, in the bytes it was framed from
  std::string_view content;  // the record content, without opcode and length
  std::uint64_t end() const { return offset + kRecordHeaderBytes + content.size(); }
};

enum class Framing { kWhole, kAtEnd, kCut };
/// Frames the record at `offset` of `bytes`: kAtEnd when `offset` is the end, kCut when its
/// header or content runs past the end (then `record` holds what was read of its header).
Framing frame(std::string_view bytes, std::uint64_t offset, Record& record);

/// The records framed one after another from `from`, chunks not entered, while they frame whole
/// and their opcode is not 0 (no record's, §Records), up to the first of kind `stop` included.
struct RecordRun {
  std::uint64_t records = 0;
  std::uint64_t data_records = 0;  // Message and Chunk records among them
  std::uint64_t end = 0;           // where the last of them ends (`from` when none)
  std::optional<Record> stop;      // the first record of kind `stop`, when one was reached
};
RecordRun run_of_records(std::string_view bytes, std::uint64_t from, std::optional<std::uint8_t> stop = {});

struct Header {
  std::string_view profile, library;
};
struct Footer {
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
struct Schema {
  std::uint16_t id = 0;
  std::string_view name, encoding, data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string_view topic, message_encoding;
};
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string_view data;
};
struct Chunk {
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0, uncompressed_bytes = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string_view compression, records;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> channel_message_counts;
};
struct SummaryOffset {
  std::uint8_t group_op = 0;
  std::uint64_t group_start = 0, group_length = 0;
};

// Each parser reads the fields the spec gives the kind and refuses (InputError naming the record)
// a field that runs past the record's content. Fields after the known ones are ignored (§Records:
// records may be extended). The views point into the record's bytes.
Header parse_header(const Record& r, const Place& place);
Footer parse_footer(const Record& r, const Place& place);
Schema parse_schema(const Record& r, const Place& place);
Channel parse_channel(const Record& r, const Place& place);
Message parse_message(const Record& r, const Place& place);
Chunk parse_chunk(const Record& r, const Place& place);
Statistics parse_statistics(const Record& r, const Place& place);
SummaryOffset parse_summary_offset(const Record& r, const Place& place);
std::uint32_t parse_data_end(const Record& r, const Place& place);
/// The kinds read only to be checked: Message Index, Chunk Index, Attachment (its crc too),
/// Attachment Index, Metadata, Metadata Index. `file_bytes` bounds the offsets an index holds.
void check_record(const Record& r, const Place& place, std::uint64_t file_bytes);

/// A name from the file, fit for a message: printable ASCII kept, other bytes as \xNN, 64 at most.
std::string printable(std::string_view s);

/// zlib's CRC-32 (the one MCAP uses: §Serialization names CRC32, ISO-HDLC), continued from `crc`.
std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0);

}  // namespace inswb::detail::ros2::mcap
