// Bag format 2.0 (wiki.ros.org/Bags/Format/2.0): after "#ROSBAG V2.0\n", records of
// <header_len u32><header: fields <len u32><name=value>><data_len u32><data>. Ops: 0x03 bag
// header, 0x05 chunk (compression, size), 0x02 message data, 0x04 index data (ver, conn, count;
// data count × (time u64, offset u32)), 0x06 chunk info (chunk_pos u64), 0x07 connection.
#include "rosbag_check.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "text_scan.hpp"

namespace inswb::detail {
namespace {

// No writer makes chunks this large (rosbag's default is 768 KiB).
constexpr std::uint32_t kMaxChunkBytes = 256u << 20;
constexpr std::size_t kMagicBytes = 13;

template <typename T>
T get(std::string_view d, std::size_t at) {
  T v;
  std::memcpy(&v, d.data() + at, sizeof v);
  return v;
}

struct Record {
  std::size_t start = 0;
  int op = -1;
  std::string_view header, data;
  std::string_view field(std::string_view name) const;
};

std::string_view Record::field(std::string_view name) const {
  for (std::size_t f = 0; f + 4 <= header.size();) {
    const auto n = get<std::uint32_t>(header, f);
    const std::string_view fv = header.substr(f + 4, n);
    if (fv.size() > name.size() && fv.substr(0, name.size()) == name && fv[name.size()] == '=')
      return fv.substr(name.size() + 1);
    f += 4 + n;
  }
  return {};
}

class Checker {
 public:
  explicit Checker(std::filesystem::path path) : path_(std::move(path)) {}
  [[noreturn]] void bad(const std::string& what, std::size_t at, const char* where = "") const {
    fail(path_, 0, 0, "corrupted or truncated bag: " + what + " (" + where + "byte " + std::to_string(at) + ")");
  }
  // The records of `d` from `pos`, each framed within `d`; `where` names the region in messages.
  std::vector<Record> records(std::string_view d, std::size_t pos, const char* where) const {
    std::vector<Record> out;
    while (pos < d.size()) {
      Record r;
      r.start = pos;
      if (d.size() - pos < 4) bad("a record is cut before its header length", pos, where);
      const auto hl = get<std::uint32_t>(d, pos);
      if (hl > d.size() - pos - 4 || d.size() - pos - 4 - hl < 4)
        bad("a record header of " + std::to_string(hl) + " bytes runs past the end", pos, where);
      r.header = d.substr(pos + 4, hl);
      const auto dl = get<std::uint32_t>(d, pos + 4 + hl);
      if (dl > d.size() - pos - 8 - hl)
        bad("record data of " + std::to_string(dl) + " bytes run past the end", pos, where);
      r.data = d.substr(pos + 8 + hl, dl);
      for (std::size_t f = 0; f + 4 <= r.header.size();) {
        const auto n = get<std::uint32_t>(r.header, f);
        if (n > r.header.size() - f - 4) bad("a header field runs past its record", pos, where);
        f += 4 + n;
        if (f < r.header.size() && r.header.size() - f < 4) bad("a header ends inside a field length", pos, where);
      }
      const std::string_view op = r.field("op");
      if (op.size() != 1) bad("a record without its op field", pos, where);
      r.op = static_cast<unsigned char>(op[0]);
      out.push_back(r);
      pos += 8 + static_cast<std::size_t>(hl) + dl;
    }
    return out;
  }
  // A connection record's data is itself a header (the message definition's fields).
  void check_fields(std::string_view h, std::size_t at) const {
    for (std::size_t f = 0; f < h.size();) {
      if (h.size() - f < 4) bad("a connection header ends inside a field length", at);
      const auto n = get<std::uint32_t>(h, f);
      if (n > h.size() - f - 4) bad("a connection header field runs past its record", at);
      f += 4 + n;
    }
  }
  std::uint32_t u32_field(const Record& r, std::string_view name) const {
    const std::string_view v = r.field(name);
    if (v.size() != 4) bad("field '" + std::string(name) + "' missing or not 4 bytes", r.start);
    return get<std::uint32_t>(v, 0);
  }
  std::uint64_t u64_field(const Record& r, std::string_view name) const {
    const std::string_view v = r.field(name);
    if (v.size() != 8) bad("field '" + std::string(name) + "' missing or not 8 bytes", r.start);
    return get<std::uint64_t>(v, 0);
  }
  // The message-record offsets of one chunk, after decompressing it.
  std::vector<std::uint32_t> chunk_messages(const Record& chunk) const {
    const std::uint32_t size = u32_field(chunk, "size");
    if (size > kMaxChunkBytes) bad("a chunk announces " + std::to_string(size) + " bytes uncompressed", chunk.start);
    const std::string_view compression = chunk.field("compression");
    std::string plain;
    if (compression == "none") {
      if (chunk.data.size() != size) bad("an uncompressed chunk's size field disagrees with its data", chunk.start);
      plain.assign(chunk.data);
    } else {
      plain.resize(size);
      std::vector<char> in(chunk.data.begin(), chunk.data.end());  // the decompressors take non-const input
      unsigned int got = size;
      int rc = 0;
      if (compression == "bz2")
        rc = BZ2_bzBuffToBuffDecompress(plain.data(), &got, in.data(), static_cast<unsigned>(in.size()), 0, 0) == BZ_OK
                 ? 0
                 : -1;
      else if (compression == "lz4")
        rc = roslz4_buffToBuffDecompress(in.data(), static_cast<unsigned>(in.size()), plain.data(), &got) == ROSLZ4_OK
                 ? 0
                 : -1;
      else
        bad("chunk compression '" + std::string(compression.substr(0, 20)) + "' is not none, bz2 or lz4", chunk.start);
      if (rc != 0 || got != size)
        bad("a " + std::string(compression) + " chunk does not decompress to its announced size", chunk.start);
    }
    std::vector<std::uint32_t> messages;
    for (const Record& r : records(plain, 0, "inside the chunk at ")) {
      if (r.op == 0x02)
        messages.push_back(static_cast<std::uint32_t>(r.start));
      else if (r.op == 0x07)
        check_fields(r.data, chunk.start);
      else
        bad("a chunk holds a record of op " + std::to_string(r.op), chunk.start);
    }
    return messages;  // ascending: the walk is in order
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

void check_bag_structure(const std::filesystem::path& path) {
  const MappedText text(path);
  const std::string_view d = text.view();
  const Checker c(path);
  const std::vector<Record> top = c.records(d, kMagicBytes, "");
  std::vector<std::size_t> starts, chunks;
  for (const Record& r : top) {
    starts.push_back(r.start);
    if (r.op == 0x05) chunks.push_back(r.start);
  }
  std::vector<std::uint32_t> messages;  // of the last chunk: its index records follow it
  bool after_chunk = false;
  for (const Record& r : top) {
    if (r.op == 0x03) {
      const std::uint64_t index = c.u64_field(r, "index_pos");
      if (index != 0 && !std::binary_search(starts.begin(), starts.end(), index) && index != d.size())
        c.bad("the bag header's index position " + std::to_string(index) + " is no record", r.start);
    } else if (r.op == 0x05) {
      messages = c.chunk_messages(r);
      after_chunk = true;
    } else if (r.op == 0x04) {
      const std::uint32_t count = c.u32_field(r, "count");
      if (!after_chunk || static_cast<std::uint64_t>(count) * 12 != r.data.size())
        c.bad("an index record does not match its chunk", r.start);
      for (std::size_t k = 0; k < count; ++k)
        if (!std::binary_search(messages.begin(), messages.end(), get<std::uint32_t>(r.data, 12 * k + 8)))
          c.bad("an index entry points at no message of its chunk", r.start);
    } else if (r.op == 0x06) {
      if (!std::binary_search(chunks.begin(), chunks.end(), c.u64_field(r, "chunk_pos")))
        c.bad("a chunk-info record points at no chunk", r.start);
      if (static_cast<std::uint64_t>(c.u32_field(r, "count")) * 8 != r.data.size())
        c.bad("a chunk-info record's count disagrees with its data", r.start);
      after_chunk = false;
    } else if (r.op == 0x07) {
      c.check_fields(r.data, r.start);
    } else if (r.op != 0x02) {
      c.bad("a record of unknown op " + std::to_string(r.op), r.start);
    }
  }
}

}  // namespace inswb::detail
