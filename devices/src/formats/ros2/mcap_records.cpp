// MCAP's records (mcap.dev/spec §Records, §Serialization): framing, the fields of each record
// kind read and bounded by the record's content, the CRC-32 the spec names (libdeflate's, Debian's).
// Written by hand because Debian 12 packages no MCAP library.
#include "mcap_records.hpp"

#include <libdeflate.h>

#include <array>
#include <inswb/devices/error.hpp>

namespace inswb::detail::ros2::mcap {
namespace {

std::uint64_t le(const char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// The fields of one record's content, read in order (§Serialization: little-endian integers,
// String and Bytes with a uint32 or uint64 length, Map and Array with a uint32 byte length).
class Fields {
 public:
  Fields(const Record& r, const Place& place, std::string_view bytes) : r_(r), place_(place), bytes_(bytes) {}
  Fields(const Record& r, const Place& place) : Fields(r, place, r.content) {}

  std::uint8_t u8(const char* field) { return static_cast<std::uint8_t>(uint(1, field)); }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(uint(2, field)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(uint(4, field)); }
  std::uint64_t u64(const char* field) { return uint(8, field); }
  std::string_view string(const char* field) { return take(u32(field), field); }
  std::string_view bytes64(const char* field) { return take(u64(field), field); }
  std::string_view rest() { return take(bytes_.size() - used_, "data"); }
  std::uint64_t used() const { return used_; }
  bool done() const { return used_ == bytes_.size(); }

  /// A Map or Array: its uint32 byte length, then entries of `entry_bytes` each when that is not 0.
  Fields group(const char* field, std::uint64_t entry_bytes = 0) {
    const std::string_view body = take(u32(field), field);
    if (entry_bytes != 0 && body.size() % entry_bytes != 0)
      refuse(place_, r_.op, r_.offset,
             std::string("its ") + field + " holds " + std::to_string(body.size()) + " bytes, not a whole number of " +
                 std::to_string(entry_bytes) + "-byte entries");
    return Fields(r_, place_, body);
  }
  /// A Map<string, string>, checked entry by entry.
  void string_map(const char* field) {
    Fields entries = group(field);
    while (!entries.done()) {
      entries.string(field);
      entries.string(field);
    }
  }

 private:
  std::uint64_t uint(int bytes, const char* field) {
    const char* p = take(static_cast<std::uint64_t>(bytes), field).data();
    return le(p, bytes);
  }
  std::string_view take(std::uint64_t n, const char* field) {
    if (n > bytes_.size() - used_)
      refuse(place_, r_.op, r_.offset,
             std::string("its ") + field + " (" + std::to_string(n) + " bytes) runs past the end of its " +
                 std::to_string(r_.content.size()) + "-byte content");
    const std::string_view v = bytes_.substr(static_cast<std::size_t>(used_), static_cast<std::size_t>(n));
    used_ += n;
    return v;
  }

  const Record& r_;
  const Place& place_;
  std::string_view bytes_;
  std::uint64_t used_ = 0;
};

// An index's offset and length must lie within the file: they are checked, never followed.
void check_span(const Record& r, const Place& place, const char* what, std::uint64_t offset, std::uint64_t length,
                std::uint64_t file_bytes) {
  if (offset > file_bytes || length > file_bytes - offset)
    refuse(place, r.op, r.offset,
           std::string(what) + " (" + std::to_string(length) + " bytes at byte " + std::to_string(offset) +
               ") lies past the file's end, byte " + std::to_string(file_bytes));
}

void check_attachment(const Record& r, const Place& place) {
  Fields f(r, place);
  f.u64("log_time");
  f.u64("create_time");
  f.string("name");
  f.string("media_type");
  f.bytes64("data");
  const std::uint64_t covered = f.used();
  // §Attachment: the crc covers the fields before it; 0 means none was computed.
  const std::uint32_t crc = f.u32("crc");
  if (crc != 0 && crc32_of(r.content.substr(0, static_cast<std::size_t>(covered))) != crc)
    refuse(place, r.op, r.offset, "its data does not match its CRC-32 (corrupted?)");
}

}  // namespace

std::string op_name(std::uint8_t op) {
  static const std::array<const char*, 16> kNames = {
      nullptr,    "Header",         "Footer",         "Schema",     "Channel",          "Message",
      "Chunk",    "Message Index",  "Chunk Index",    "Attachment", "Attachment Index", "Statistics",
      "Metadata", "Metadata Index", "Summary Offset", "Data End"};
  if (op < kNames.size() && kNames[op]) return kNames[op];
  static const char kHex[] = "0123456789abcdef";
  return std::string("record 0x") + kHex[op >> 4] + kHex[op & 15];
}

std::string describe(const Place& place, std::uint8_t op, std::uint64_t offset) {
  if (!place.chunk_offset) return op_name(op) + " at byte " + std::to_string(offset);
  return "chunk at byte " + std::to_string(*place.chunk_offset) + ": " + op_name(op) + " record at byte " +
         std::to_string(offset) + " of its " + std::to_string(place.chunk_bytes) + " decompressed bytes";
}

void refuse(const Place& place, std::uint8_t op, std::uint64_t offset, const std::string& why) {
  throw InputError(place.file.string(), 0, 0, describe(place, op, offset) + ": " + why);
}

Framing frame(std::string_view bytes, std::uint64_t offset, Record& record) {
  record = Record{};
  record.offset = offset;
  if (offset >= bytes.size()) return offset == bytes.size() ? Framing::kAtEnd : Framing::kCut;
  const std::uint64_t left = bytes.size() - offset;
  record.op = static_cast<std::uint8_t>(bytes[static_cast<std::size_t>(offset)]);
  if (left < kRecordHeaderBytes) return Framing::kCut;
  const std::uint64_t length = le(bytes.data() + offset + 1, 8);
  if (length > left - kRecordHeaderBytes) return Framing::kCut;
  record.content =
      bytes.substr(static_cast<std::size_t>(offset + kRecordHeaderBytes), static_cast<std::size_t>(length));
  return Framing::kWhole;
}

RecordRun run_of_records(std::string_view bytes, std::uint64_t from, std::optional<std::uint8_t> stop) {
  RecordRun run;
  run.end = from;
  Record r;
  while (frame(bytes, run.end, r) == Framing::kWhole && r.op != 0) {
    ++run.records;
    if (r.op == kMessage || r.op == kChunk) ++run.data_records;
    run.end = r.end();
    if (stop && r.op == *stop) {
      run.stop = r;
      break;
    }
  }
  return run;
}

Header parse_header(const Record& r, const Place& place) {
  Fields f(r, place);
  Header h;
  h.profile = f.string("profile");
  h.library = f.string("library");
  return h;
}

Footer parse_footer(const Record& r, const Place& place) {
  Fields f(r, place);
  Footer footer;
  footer.summary_start = f.u64("summary_start");
  footer.summary_offset_start = f.u64("summary_offset_start");
  footer.summary_crc = f.u32("summary_crc");
  return footer;
}

Schema parse_schema(const Record& r, const Place& place) {
  Fields f(r, place);
  Schema s;
  s.id = f.u16("id");
  s.name = f.string("name");
  s.encoding = f.string("encoding");
  s.data = f.string("data");
  return s;
}

Channel parse_channel(const Record& r, const Place& place) {
  Fields f(r, place);
  Channel c;
  c.id = f.u16("id");
  c.schema_id = f.u16("schema_id");
  c.topic = f.string("topic");
  c.message_encoding = f.string("message_encoding");
  f.string_map("metadata");
  return c;
}

Message parse_message(const Record& r, const Place& place) {
  Fields f(r, place);
  Message m;
  m.channel_id = f.u16("channel_id");
  m.sequence = f.u32("sequence");
  m.log_time_ns = f.u64("log_time");
  m.publish_time_ns = f.u64("publish_time");
  m.data = f.rest();
  return m;
}

Chunk parse_chunk(const Record& r, const Place& place) {
  Fields f(r, place);
  Chunk c;
  c.message_start_time_ns = f.u64("message_start_time");
  c.message_end_time_ns = f.u64("message_end_time");
  c.uncompressed_bytes = f.u64("uncompressed_size");
  c.uncompressed_crc = f.u32("uncompressed_crc");
  c.compression = f.string("compression");
  c.records = f.bytes64("records");
  return c;
}

Statistics parse_statistics(const Record& r, const Place& place) {
  Fields f(r, place);
  Statistics s;
  s.message_count = f.u64("message_count");
  f.u16("schema_count");
  f.u32("channel_count");
  f.u32("attachment_count");
  f.u32("metadata_count");
  f.u32("chunk_count");
  f.u64("message_start_time");
  f.u64("message_end_time");
  Fields counts = f.group("channel_message_counts", 2 + 8);
  s.channel_message_counts.reserve(static_cast<std::size_t>(r.content.size() / 10));  // bounded by the bytes
  while (!counts.done()) {
    const std::uint16_t channel = counts.u16("channel_message_counts");
    s.channel_message_counts.emplace_back(channel, counts.u64("channel_message_counts"));
  }
  return s;
}

SummaryOffset parse_summary_offset(const Record& r, const Place& place) {
  Fields f(r, place);
  SummaryOffset s;
  s.group_op = f.u8("group_opcode");
  s.group_start = f.u64("group_start");
  s.group_length = f.u64("group_length");
  return s;
}

std::uint32_t parse_data_end(const Record& r, const Place& place) { return Fields(r, place).u32("data_section_crc"); }

void check_record(const Record& r, const Place& place, std::uint64_t file_bytes) {
  Fields f(r, place);
  switch (r.op) {
    case kMessageIndex:
      f.u16("channel_id");
      f.group("records", 8 + 8);
      break;
    case kChunkIndex: {
      f.u64("message_start_time");
      f.u64("message_end_time");
      const std::uint64_t chunk_offset = f.u64("chunk_start_offset");
      check_span(r, place, "its chunk", chunk_offset, f.u64("chunk_length"), file_bytes);
      Fields offsets = f.group("message_index_offsets", 2 + 8);
      while (!offsets.done()) {
        offsets.u16("message_index_offsets");
        check_span(r, place, "a message index", offsets.u64("message_index_offsets"), 0, file_bytes);
      }
      f.u64("message_index_length");
      f.string("compression");
      f.u64("compressed_size");
      f.u64("uncompressed_size");
      break;
    }
    case kAttachment:
      check_attachment(r, place);
      break;
    case kAttachmentIndex: {
      const std::uint64_t offset = f.u64("offset");
      check_span(r, place, "its attachment", offset, f.u64("length"), file_bytes);
      f.u64("log_time");
      f.u64("create_time");
      f.u64("data_size");
      f.string("name");
      f.string("media_type");
      break;
    }
    case kMetadata:
      f.string("name");
      f.string_map("metadata");
      break;
    case kMetadataIndex: {
      const std::uint64_t offset = f.u64("offset");
      check_span(r, place, "its metadata", offset, f.u64("length"), file_bytes);
      f.string("name");
      break;
    }
    default:
      break;
  }
}

// libdeflate's CRC-32 (the IEEE polynomial MCAP names, mcap.dev/spec §CRC) folds with PCLMULQDQ:
// several times zlib 1.2.13's, and the CRCs of a zstd MCAP cover ~5 times its size.
std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc) {
  return static_cast<std::uint32_t>(::libdeflate_crc32(crc, bytes.data(), bytes.size()));
}

// A name from the file, fit for a message: printable ASCII kept, other bytes as \xNN, 64 at most.
std::string printable(std::string_view s) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  for (const char ch : s.substr(0, 64)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      out += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
    }
  }
  return s.size() > 64 ? out + "..." : out;
}

}  // namespace inswb::detail::ros2::mcap
