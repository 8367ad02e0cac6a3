// The MCAP storage: the project's fixtures written by Foxglove's @mcap/core (tests/fixtures/ros2),
// and, for the layouts and corruptions that writer does not make, files built byte by byte here
// after mcap.dev/spec (a test-only builder: the reader's code is not used to write them).
#include <gtest/gtest.h>
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <inswb/devices/error.hpp>

#include "formats/ros2/decompress.hpp"
#include "formats/ros2/message_source.hpp"
#include "shared_data.hpp"

namespace {

using inswb::InputError;
using inswb::detail::ros2::Compression;
using inswb::detail::ros2::decompress;
using inswb::detail::ros2::Message;
using inswb::detail::ros2::open_mcap;
namespace fs = std::filesystem;

// ---- a test-only MCAP byte builder (mcap.dev/spec §Records, §Serialization) ----

std::string le(std::uint64_t v, int bytes) {
  std::string s;
  for (int i = 0; i < bytes; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}
std::string str(const std::string& s) { return le(s.size(), 4) + s; }
std::string record(std::uint8_t op, const std::string& content) {
  return std::string(1, static_cast<char>(op)) + le(content.size(), 8) + content;
}
std::uint32_t crc_of(const std::string& s) {
  return static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
}
const std::string kMagic("\x89MCAP0\r\n", 8);
const std::string kHeader = record(0x01, str("ros2") + str("inswb test builder"));
const std::size_t kFirstRecord = kMagic.size() + kHeader.size();

std::string schema_record(std::uint16_t id, const std::string& name, const std::string& text) {
  return record(0x03, le(id, 2) + str(name) + str("ros2msg") + str(text));
}
std::string channel_record(std::uint16_t id, std::uint16_t schema, const std::string& topic) {
  const std::string metadata = str("offered_qos_profiles") + str("");
  return record(0x04, le(id, 2) + le(schema, 2) + str(topic) + str("cdr") + le(metadata.size(), 4) + metadata);
}
std::string message_record(std::uint16_t channel, std::uint32_t seq, std::uint64_t t_ns, const std::string& data) {
  return record(0x05, le(channel, 2) + le(seq, 4) + le(t_ns, 8) + le(t_ns, 8) + data);
}

std::string lz4_of(const std::string& s) {
  std::string out(LZ4F_compressFrameBound(s.size(), nullptr), '\0');
  out.resize(LZ4F_compressFrame(out.data(), out.size(), s.data(), s.size(), nullptr));
  return out;
}
std::string zstd_of(const std::string& s) {
  std::string out(ZSTD_compressBound(s.size()), '\0');
  out.resize(ZSTD_compress(out.data(), out.size(), s.data(), s.size(), 3));
  return out;
}
// A zstd stream without a content size in its frame header (what streaming writers make).
std::string zstd_streamed(const std::string& s) {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  std::string out(ZSTD_compressBound(s.size()) + 64, '\0');
  ZSTD_inBuffer in{s.data(), s.size(), 0};
  ZSTD_outBuffer o{out.data(), out.size(), 0};
  ZSTD_compressStream2(c, &o, &in, ZSTD_e_continue);
  while (ZSTD_compressStream2(c, &o, &in, ZSTD_e_end) != 0) {
  }
  ZSTD_freeCCtx(c);
  out.resize(o.pos);
  return out;
}

std::string chunk_record(const std::string& records, const std::string& compression, bool with_crc = true,
                         std::uint64_t announced = ~0ull) {
  const std::string packed = compression == "lz4"    ? lz4_of(records)
                             : compression == "zstd" ? zstd_of(records)
                                                     : records;
  return record(0x06, le(1, 8) + le(2, 8) + le(announced == ~0ull ? records.size() : announced, 8) +
                          le(with_crc ? crc_of(records) : 0, 4) + str(compression) + le(packed.size(), 8) + packed);
}

struct Layout {
  std::string compression;  // "", "lz4", "zstd"
  bool chunked = true;
  bool summary = true;
  bool footer = true;
  int messages = 40;
  int per_chunk = 7;
};

// Two topics: /imu (sensor_msgs/msg/Imu) and /temp (a channel without schema), messages alternating.
std::string payload(int i) {
  return "payload#" + std::to_string(i) + std::string(static_cast<std::size_t>(i % 5), 'x');
}

std::string build(const Layout& l) {
  std::string file = kMagic + kHeader;
  const std::string defs = schema_record(1, "sensor_msgs/msg/Imu", "std_msgs/Header header\n") +
                           channel_record(3, 1, "/imu") + channel_record(4, 0, "/temp");
  std::string pending = defs;
  for (int i = 0; i < l.messages; ++i) {
    pending += message_record(i % 2 ? 4 : 3, static_cast<std::uint32_t>(i), 1000 + 10 * static_cast<std::uint64_t>(i),
                              payload(i));
    if (l.chunked && ((i + 1) % l.per_chunk == 0 || i + 1 == l.messages)) {
      file += chunk_record(pending, l.compression);
      file += record(0x07, le(3, 2) + le(16, 4) + le(1, 8) + le(0, 8));  // a Message Index
      pending.clear();
    }
  }
  file += pending + record(0x0C, str("info") + le(0, 4));  // a Metadata record
  if (!l.footer) return file;
  file += record(0x0F, le(crc_of(file), 4));
  std::string summary;
  if (l.summary) {
    const std::string counts = le(3, 2) + le((l.messages + 1) / 2, 8) + le(4, 2) + le(l.messages / 2, 8);
    summary = defs + record(0x0B, le(l.messages, 8) + le(1, 2) + le(2, 4) + le(0, 4) + le(1, 4) + le(1, 4) + le(0, 8) +
                                      le(0, 8) + le(counts.size(), 4) + counts);
  }
  const std::uint64_t summary_start = summary.empty() ? 0 : file.size();
  const std::string footer_head = std::string(1, '\x02') + le(20, 8) + le(summary_start, 8) + le(0, 8);
  file += summary + footer_head + le(crc_of(summary + footer_head), 4) + kMagic;
  return file;
}

fs::path write_file(const std::string& name, const std::string& bytes) {
  static const fs::path dir = inswb::testsupport::temp_dir("mcap");
  const fs::path p = dir / name;
  fs::remove(p);  // a new file: rewriting one in place makes ext4 flush it (auto_da_alloc), 3 ms each
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

struct Read {
  std::vector<std::string> topics;  // "name|type|encoding|schema_encoding|count"
  std::vector<std::string> payloads;
  std::vector<std::int64_t> times_ns;
  std::vector<std::string> wheres;
  std::vector<std::string> notes;
};

Read read_all(const fs::path& p) {
  Read out;
  const auto source = open_mcap(p);
  std::vector<std::size_t> all;
  for (const auto& t : source->topics()) {
    out.topics.push_back(t.name + "|" + t.type + "|" + t.encoding + "|" + t.schema_encoding + "|" +
                         std::to_string(t.message_count));
    all.push_back(all.size());
  }
  source->read(all, [&](const Message& m) {
    out.payloads.push_back(source->topics()[m.topic].name + ":" + std::string(m.data));
    out.times_ns.push_back(m.log_time_ns);
    out.wheres.push_back(source->where(m));
  });
  out.notes = source->notes();
  return out;
}

std::string error_of(const fs::path& p) {
  try {
    read_all(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<std::string> expected_payloads(int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) v.push_back((i % 2 ? "/temp:" : "/imu:") + payload(i));
  return v;
}

// ---- decompress ----

TEST(Decompress, FramesOfBothFormatsIncludingSeveralAndWithoutContentSize) {
  const std::string text(100000, 'a');
  std::string out;
  decompress(Compression::kLz4, lz4_of(text) + lz4_of("tail"), std::nullopt, 1 << 20, out, "f", "here");
  EXPECT_EQ(out, text + "tail");
  decompress(Compression::kZstd, zstd_streamed(text) + zstd_of("tail"), text.size() + 4, 1 << 20, out, "f", "here");
  EXPECT_EQ(out, text + "tail");
  decompress(Compression::kNone, "abc", 3, 10, out, "f", "here");
  EXPECT_EQ(out, "abc");
}

// The output buffer grows by doubling from 64 KiB: an output that ends a frame exactly on a full
// buffer must not be taken for a frame still going on.
TEST(Decompress, AnOutputThatFillsTheBufferExactlyIsWhole) {
  for (const std::size_t n : {std::size_t{65536}, std::size_t{131072}, std::size_t{196608}}) {
    std::string text(n, 'b');
    for (std::size_t i = 0; i < n; i += 97) text[i] = static_cast<char>(i);
    std::string out;
    for (const std::optional<std::uint64_t> expected :
         {std::optional<std::uint64_t>{}, std::optional<std::uint64_t>{n}}) {
      decompress(Compression::kZstd, zstd_of(text), expected, 1 << 20, out, "f", "here");
      EXPECT_EQ(out, text);
      decompress(Compression::kZstd, zstd_streamed(text), expected, 1 << 20, out, "f", "here");
      EXPECT_EQ(out, text);
      decompress(Compression::kLz4, lz4_of(text), expected, 1 << 20, out, "f", "here");
      EXPECT_EQ(out, text);
    }
  }
}

TEST(Decompress, RefusesGarbageCutFramesOtherSizesAndTooMuch) {
  const std::string text(100000, 'a');
  std::string out;
  const auto why = [&](Compression c, const std::string& in, std::optional<std::uint64_t> expected,
                       std::uint64_t max) -> std::string {
    try {
      decompress(c, in, expected, max, out, "f.mcap", "Chunk at byte 9");
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(why(Compression::kLz4, "garbage!", std::nullopt, 1000).find("Chunk at byte 9: corrupt lz4"),
            std::string::npos);
  EXPECT_NE(why(Compression::kZstd, "garbage!", std::nullopt, 1000).find("corrupt zstd"), std::string::npos);
  const std::string z = zstd_of(text), l = lz4_of(text);
  EXPECT_NE(why(Compression::kZstd, z.substr(0, z.size() - 3), std::nullopt, 1 << 20).find("ends inside a frame"),
            std::string::npos);
  EXPECT_NE(why(Compression::kLz4, l.substr(0, l.size() - 3), std::nullopt, 1 << 20).find("ends inside a frame"),
            std::string::npos);
  EXPECT_NE(why(Compression::kZstd, z, 99999, 1 << 20).find("more than the 99999 bytes announced"), std::string::npos);
  EXPECT_NE(why(Compression::kLz4, l, 100001, 1 << 20).find("not the 100001 bytes announced"), std::string::npos);
  EXPECT_NE(why(Compression::kLz4, l, std::nullopt, 5000).find("more than the 5000 bytes allowed"), std::string::npos);
  EXPECT_NE(why(Compression::kZstd, z, 1ull << 40, 1 << 20).find("announces"), std::string::npos);
  EXPECT_NE(why(Compression::kNone, "abcd", 3, 10).find("announced"), std::string::npos);
}

// ---- MCAP files built here ----

TEST(McapBuilt, EveryLayoutGivesTheSameTopicsAndMessages) {
  const std::vector<Layout> layouts = {{"", true, true, true},  {"lz4", true, true, true},   {"zstd", true, true, true},
                                       {"", false, true, true}, {"zstd", true, false, true}, {"", false, false, true}};
  for (const Layout& l : layouts) {
    SCOPED_TRACE("compression '" + l.compression + "' chunked " + std::to_string(l.chunked) + " summary " +
                 std::to_string(l.summary));
    const Read r = read_all(write_file("layout.mcap", build(l)));
    // The counts come from the Statistics, or from the scan when there is no summary.
    EXPECT_EQ(r.topics, (std::vector<std::string>{"/imu|sensor_msgs/msg/Imu|cdr|ros2msg|20", "/temp||cdr||20"}));
    EXPECT_EQ(r.payloads, expected_payloads(40));
    ASSERT_EQ(r.times_ns.size(), 40u);
    EXPECT_EQ(r.times_ns[39], 1390);
    EXPECT_TRUE(r.notes.empty());
  }
}

TEST(McapBuilt, WhereNamesTheChunkAndTheRecordInside) {
  Layout l{"zstd", true, true, true};
  const Read r = read_all(write_file("where.mcap", build(l)));
  ASSERT_FALSE(r.wheres.empty());
  // The first chunk follows the magic and the Header; its first message follows the Schema and
  // the two Channels, and it holds 7 messages.
  const std::size_t defs = schema_record(1, "sensor_msgs/msg/Imu", "std_msgs/Header header\n").size() +
                           channel_record(3, 1, "/imu").size() + channel_record(4, 0, "/temp").size();
  std::size_t chunk_bytes = defs;
  for (int i = 0; i < 7; ++i) chunk_bytes += message_record(0, 0, 0, payload(i)).size();
  EXPECT_EQ(r.wheres[0], "chunk at byte " + std::to_string(kFirstRecord) + ": message record at byte " +
                             std::to_string(defs) + " of its " + std::to_string(chunk_bytes) + " decompressed bytes");
  EXPECT_EQ(r.wheres[7].rfind("chunk at byte ", 0), 0u);
  EXPECT_NE(r.wheres[7], r.wheres[0]);
  const Read flat = read_all(write_file("flat.mcap", build(Layout{"", false, true, true})));
  EXPECT_EQ(flat.wheres[0].rfind("message record at byte ", 0), 0u) << flat.wheres[0];
}

TEST(McapBuilt, OnlyTheWantedTopicsAreHandedOver) {
  const auto source = open_mcap(write_file("wanted.mcap", build(Layout{"lz4", true, true, true})));
  std::vector<std::string> got;
  source->read({1}, [&](const Message& m) { got.push_back(std::string(m.data)); });
  ASSERT_EQ(got.size(), 20u);
  EXPECT_EQ(got[0], payload(1));
}

TEST(McapBuilt, UnknownRecordsAreSkipped) {
  // §Records: readers ignore unknown opcodes, in the data section and inside chunks.
  const std::string defs = schema_record(1, "sensor_msgs/msg/Imu", "") + channel_record(1, 1, "/imu");
  const std::string inner = defs + record(0x81, "whatever") + message_record(1, 0, 5, "m0");
  const std::string file = kMagic + record(0x01, str("ros2") + str("")) + record(0x90, std::string(3, '\0')) +
                           chunk_record(inner, "lz4") + record(0x0F, le(0, 4)) +
                           record(0x02, le(0, 8) + le(0, 8) + le(0, 4)) + kMagic;
  const Read r = read_all(write_file("unknown.mcap", file));
  EXPECT_EQ(r.payloads, std::vector<std::string>{"/imu:m0"});
}

TEST(McapBuilt, AFileCutShortIsReadUpToItsLastWholeRecordWithANote) {
  const std::string whole = build(Layout{"zstd", true, false, false, 40, 7});
  const Read r = read_all(write_file("nofooter.mcap", whole));
  EXPECT_EQ(r.payloads, expected_payloads(40));
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("ends without its footer"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("mcap recover"), std::string::npos);
  EXPECT_NE(r.notes[0].find("; 0 bytes after it were dropped"), std::string::npos) << r.notes[0];
  // Cut inside the last chunk: that chunk goes as a whole.
  const Read cut = read_all(write_file("cut.mcap", whole.substr(0, whole.size() - 60)));
  EXPECT_LT(cut.payloads.size(), 40u);
  const std::vector<std::string> all = expected_payloads(40);
  EXPECT_TRUE(std::equal(cut.payloads.begin(), cut.payloads.end(), all.begin()));
  ASSERT_EQ(cut.notes.size(), 1u);
  EXPECT_NE(cut.notes[0].find("bytes after it were dropped"), std::string::npos);
}

TEST(McapBuilt, EveryTruncationReadsAPrefixWithTheNoteOrIsRefused) {
  for (const Layout& l : {Layout{"lz4", true, true, true, 12, 4}, Layout{"", false, true, true, 12, 4},
                          Layout{"zstd", true, false, true, 12, 5}}) {
    const std::string whole = build(l);
    const std::vector<std::string> all = expected_payloads(12);
    for (std::size_t n = 0; n < whole.size(); ++n) {
      SCOPED_TRACE("cut at " + std::to_string(n) + " of " + std::to_string(whole.size()));
      const fs::path p = write_file("trunc.mcap", whole.substr(0, n));
      try {
        const Read r = read_all(p);
        ASSERT_LE(r.payloads.size(), all.size());
        EXPECT_TRUE(std::equal(r.payloads.begin(), r.payloads.end(), all.begin()));
        ASSERT_EQ(r.notes.size(), 1u);
        EXPECT_NE(r.notes[0].find("ends without its footer"), std::string::npos);
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("trunc.mcap"), std::string::npos) << e.what();
      }
    }
  }
}

// A chunk's records with one byte changed: uncompressed, the CRC refuses them; compressed, the
// decompressor or the CRC does. Either way the message names the chunk.
TEST(McapBuilt, AFlippedByteInAChunkIsRefusedNamingTheChunk) {
  for (const std::string compression : {"", "lz4", "zstd"}) {
    std::string bytes = build(Layout{compression, true, true, true});
    ASSERT_EQ(bytes[kFirstRecord], '\x06');
    const std::size_t records = kFirstRecord + 9 + 8 + 8 + 8 + 4 + 4 + compression.size() + 8;
    bytes[records + 40] ^= 0x20;
    const std::string why = error_of(write_file("flip.mcap", bytes));
    EXPECT_NE(why.find("Chunk at byte " + std::to_string(kFirstRecord) + ": "), std::string::npos) << why;
  }
  std::string bytes = build(Layout{"", true, true, true});
  bytes[bytes.find("payload#3")] = 'P';
  EXPECT_NE(
      error_of(write_file("flip.mcap", bytes))
          .find("Chunk at byte " + std::to_string(kFirstRecord) + ": its records do not match their uncompressed_crc"),
      std::string::npos);
}

std::string one_chunk_file(const std::string& chunk) {
  return kMagic + kHeader + chunk + record(0x0F, le(0, 4)) + record(0x02, le(0, 8) + le(0, 8) + le(0, 4)) + kMagic;
}

TEST(McapBuilt, ChunksWithLyingSizesGarbageOrUnknownCompressionAreRefused) {
  const std::string inner = schema_record(1, "x", "") + channel_record(1, 1, "/imu") + message_record(1, 0, 5, "m0");
  const auto why = [&](const std::string& chunk) { return error_of(write_file("bad.mcap", one_chunk_file(chunk))); };
  EXPECT_NE(why(chunk_record(inner, "zstd", true, 1ull << 40))
                .find("Chunk at byte " + std::to_string(kFirstRecord) + ": its uncompressed_size"),
            std::string::npos);
  EXPECT_NE(why(chunk_record(inner, "lz4", true, inner.size() + 1)).find("announced"), std::string::npos);
  EXPECT_NE(why(chunk_record(inner, "", true, inner.size() - 1)).find("not its uncompressed_size"), std::string::npos);
  std::string lz4 = chunk_record(inner, "lz4", false);
  lz4.replace(lz4.size() - 20, 10, "0123456789");
  EXPECT_NE(why(lz4).find("lz4"), std::string::npos) << why(lz4);
  const std::string garbage =
      record(0x06, le(0, 8) + le(0, 8) + le(10, 8) + le(0, 4) + str("zstd") + le(10, 8) + "0123456789");
  EXPECT_NE(why(garbage).find("Chunk at byte " + std::to_string(kFirstRecord) + ": corrupt zstd data"),
            std::string::npos)
      << why(garbage);
  EXPECT_NE(why(chunk_record(inner, "bz2")).find("compression 'bz2' is not supported"), std::string::npos);
  // A record inside the chunk whose length runs past the chunk's records.
  const std::string bad_inner = inner.substr(0, inner.size() - 1);
  EXPECT_NE(why(chunk_record(bad_inner, ""))
                .find("chunk at byte " + std::to_string(kFirstRecord) + ": Message record at byte"),
            std::string::npos)
      << why(chunk_record(bad_inner, ""));
}

TEST(McapBuilt, BrokenFramingMagicAndCrcsAreRefused) {
  std::string bytes = build(Layout{"", false, true, true});
  EXPECT_NE(error_of(write_file("magic.mcap", "\x89MCAX0\r\n" + bytes.substr(8))).find("not an MCAP file"),
            std::string::npos);
  EXPECT_NE(error_of(write_file("short.mcap", bytes.substr(0, 12))).find("Header at byte 8"), std::string::npos);
  EXPECT_NE(error_of(write_file("empty.mcap", "")).find("not an MCAP file"), std::string::npos);
  // A record whose length goes past the data section, in a file with its footer.
  std::string longer = bytes;
  ASSERT_EQ(longer[kFirstRecord], '\x03');  // the Schema
  longer[kFirstRecord + 1 + 6] = '\x7f';
  const std::string why = error_of(write_file("length.mcap", longer));
  EXPECT_NE(why.find("runs past the end of the data section"), std::string::npos) << why;
  // The data section's CRC (Data End) and the summary's (Footer).
  std::string flipped = bytes;
  flipped[flipped.find("payload#2")] = 'q';
  EXPECT_NE(error_of(write_file("datacrc.mcap", flipped)).find("data_section_crc"), std::string::npos);
  std::string summary = bytes;
  summary[summary.rfind("/imu")] = 'X';
  EXPECT_NE(error_of(write_file("summarycrc.mcap", summary)).find("summary_crc"), std::string::npos);
  // Trailing magic without a footer before it.
  std::string no_footer = bytes;
  no_footer[no_footer.size() - 8 - 29] = '\x05';
  EXPECT_NE(error_of(write_file("footer.mcap", no_footer)).find("Footer at byte"), std::string::npos);
}

TEST(McapBuilt, AMessageBeforeItsChannelIsRefused) {
  const std::string file = kMagic + kHeader + message_record(9, 0, 1, "x") + record(0x0F, le(0, 4)) +
                           record(0x02, le(0, 8) + le(0, 8) + le(0, 4)) + kMagic;
  EXPECT_NE(error_of(write_file("orphan.mcap", file))
                .find("Message at byte " + std::to_string(kFirstRecord) + ": its channel 9 has no Channel record"),
            std::string::npos);
}

// A file with its footer and a summary that lacks what the reader needs, or lacks a channel.
std::string with_summary(const std::string& data_records, const std::string& summary) {
  std::string file = kMagic + kHeader + data_records;
  file += record(0x0F, le(0, 4));
  const std::string head = std::string(1, '\x02') + le(20, 8) + le(file.size(), 8) + le(0, 8);
  return file + summary + head + le(0, 4) + kMagic;
}

TEST(McapBuilt, ASummaryWithoutChannelsIsReplacedByTheScan) {
  const std::string data = schema_record(1, "sensor_msgs/msg/Imu", "") + channel_record(3, 1, "/imu") +
                           message_record(3, 0, 5, "m0") + message_record(3, 1, 6, "m1");
  // Statistics only (counts 7): the scan finds the channel and counts its messages itself.
  const std::string counts = le(3, 2) + le(7, 8);
  const std::string stats = record(0x0B, le(7, 8) + le(1, 2) + le(1, 4) + le(0, 4) + le(0, 4) + le(0, 4) + le(0, 8) +
                                             le(0, 8) + le(counts.size(), 4) + counts);
  const Read r = read_all(write_file("stats_only.mcap", with_summary(data, stats)));
  EXPECT_EQ(r.topics, std::vector<std::string>{"/imu|sensor_msgs/msg/Imu|cdr|ros2msg|2"});
  EXPECT_EQ(r.payloads, (std::vector<std::string>{"/imu:m0", "/imu:m1"}));
}

TEST(McapBuilt, AChannelMissingFromTheSummaryIsNotedAndItsMessagesSkipped) {
  const std::string defs = schema_record(1, "sensor_msgs/msg/Imu", "") + channel_record(3, 1, "/imu");
  const std::string data =
      defs + channel_record(4, 0, "/extra") + message_record(4, 0, 5, "e0") + message_record(3, 1, 6, "m1");
  const Read r = read_all(write_file("partial_summary.mcap", with_summary(data, defs)));
  EXPECT_EQ(r.topics, std::vector<std::string>{"/imu|sensor_msgs/msg/Imu|cdr|ros2msg|0"});
  EXPECT_EQ(r.payloads, std::vector<std::string>{"/imu:m1"});
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("channel 4 (/extra) is in the data section but not in the summary"), std::string::npos);
}

// Data records, what follows the Data End, a summary, and a footer whose summary_start is the
// given offset (the summary's own when ~0, 0 when there is none).
std::string with_footer_at(const std::string& data, const std::string& after_data_end, const std::string& summary,
                           std::uint64_t summary_start = ~0ull) {
  const std::string file = kMagic + kHeader + data + record(0x0F, le(0, 4)) + after_data_end;
  if (summary_start == ~0ull) summary_start = summary.empty() ? 0 : file.size();
  return file + summary + record(0x02, le(summary_start, 8) + le(0, 8) + le(0, 4)) + kMagic;
}

// mcap.dev/spec §File Structure: the summary starts where the data section's Data End ends. One
// said to start amid the messages made the reader return those before it, without a word.
TEST(McapBuilt, ASummaryStartInsideTheDataSectionIsRefusedNamingBothOffsets) {
  const std::string defs = schema_record(1, "sensor_msgs/msg/Imu", "") + channel_record(1, 1, "/imu");
  std::string messages;
  for (int i = 0; i < 4; ++i) messages += message_record(1, static_cast<std::uint32_t>(i), 5 + i, "m");
  const std::uint64_t data_end = kFirstRecord + defs.size() + messages.size();
  const std::uint64_t footer = data_end + 13 + defs.size();
  const std::string at = "Footer at byte " + std::to_string(footer) + ": the summary section is said to start at byte ";
  const std::string inside =
      ", inside the data section, whose Data End record lies at byte " + std::to_string(data_end);
  // At the third message, at the first record, and amid a message whose data ends like a Data End.
  const std::uint64_t third = kFirstRecord + defs.size() + messages.size() / 2;
  EXPECT_EQ(error_of(write_file("ss.mcap", with_footer_at(defs + messages, "", defs, third))),
            write_file("ss.mcap", "").string() + ": " + at + std::to_string(third) + inside + " (corrupted?)");
  EXPECT_NE(error_of(write_file("ss.mcap", with_footer_at(defs + messages, "", defs, kFirstRecord)))
                .find(at + std::to_string(kFirstRecord) + inside),
            std::string::npos);
  const std::string fake = message_record(1, 9, 9, record(0x0F, le(0, 4)));
  const std::uint64_t after_fake = kFirstRecord + defs.size() + fake.size();
  const std::string why = error_of(write_file("ss.mcap", with_footer_at(defs + fake + messages, "", defs, after_fake)));
  EXPECT_NE(why.find("the summary section is said to start at byte " + std::to_string(after_fake) +
                     ", inside the data section, whose Data End record lies at byte " +
                     std::to_string(data_end + fake.size())),
            std::string::npos)
      << why;
}

TEST(McapBuilt, AFileWithItsFooterButNoDataEndIsRefused) {
  const std::string file = kMagic + kHeader + schema_record(1, "x", "") + channel_record(1, 1, "/imu") +
                           message_record(1, 0, 5, "m") + record(0x02, le(0, 8) + le(0, 8) + le(0, 4)) + kMagic;
  const std::string why = error_of(write_file("no_data_end.mcap", file));
  EXPECT_NE(why.find("has no Data End record before the footer at byte " + std::to_string(file.size() - 8 - 29)),
            std::string::npos)
      << why;
}

// Records after the Data End lie in no section: they are not read, and a note says so.
TEST(McapBuilt, RecordsAfterTheDataEndAreNotedNotRead) {
  const std::string defs = schema_record(1, "sensor_msgs/msg/Imu", "") + channel_record(1, 1, "/imu");
  const std::string data = defs + message_record(1, 0, 5, "m0");
  const std::string after = message_record(1, 1, 6, "m1") + message_record(1, 2, 7, "m2") + "\x03junk";
  const std::uint64_t data_end = kFirstRecord + data.size(), footer = data_end + 13 + after.size();
  for (const bool summary : {false, true}) {
    SCOPED_TRACE(summary ? "before a summary" : "before the footer");
    const Read r = read_all(write_file("after.mcap", with_footer_at(data, after, summary ? defs : "")));
    EXPECT_EQ(r.payloads, std::vector<std::string>{"/imu:m0"});
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_EQ(r.notes[0], "bytes " + std::to_string(data_end + 13) + " to " + std::to_string(footer) +
                              ", after the Data End record at byte " + std::to_string(data_end) + " and before the " +
                              (summary ? "summary section" : "footer") +
                              ", lie in no section of the file (mcap.dev/spec §File Structure): they were not read (2 "
                              "records, 2 of them Message or Chunk records, then 5 bytes of no record)");
  }
}

// 20000 channels of distinct topics: merged by a map, not by a search of the topic list (65536
// took 12 s that way).
std::string many_channels(int n) {
  std::string data = schema_record(1, "sensor_msgs/msg/Imu", "std_msgs/Header header\n");
  for (int i = 1; i <= n; ++i) data += channel_record(static_cast<std::uint16_t>(i), 1, "/t" + std::to_string(i));
  for (int i = 1; i <= n; i += n / 4)
    data += message_record(static_cast<std::uint16_t>(i), 0, 5, "m" + std::to_string(i));
  return data;
}

TEST(McapBuilt, TwentyThousandChannelsOfDistinctTopicsAreListedOnceEach) {
  const int n = 20000;
  const Read r =
      read_all(write_file("channels.mcap", with_summary(many_channels(n) + channel_record(n + 1, 1, "/t7"), "")));
  ASSERT_EQ(r.topics.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(r.topics[0], "/t1|sensor_msgs/msg/Imu|cdr|ros2msg|1");
  EXPECT_EQ(r.topics[6], "/t7|sensor_msgs/msg/Imu|cdr|ros2msg|0");  // channel 20001 joins channel 7's topic
  EXPECT_EQ(r.topics[n - 1], "/t20000|sensor_msgs/msg/Imu|cdr|ros2msg|0");
  EXPECT_EQ(r.payloads, (std::vector<std::string>{"/t1:m1", "/t5001:m5001", "/t10001:m10001", "/t15001:m15001"}));
  EXPECT_TRUE(r.notes.empty());
}

TEST(McapBuilt, ThousandsOfChannelsMissingFromTheSummaryGiveOneNote) {
  const std::string summary = schema_record(1, "sensor_msgs/msg/Imu", "") + channel_record(1, 1, "/t1");
  const Read r = read_all(write_file("skipped.mcap", with_summary(many_channels(20000), summary)));
  EXPECT_EQ(r.payloads, std::vector<std::string>{"/t1:m1"});
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0],
            "19999 channels (2 (/t2), 3 (/t3), 4 (/t4), ...) are in the data section but not in the summary: their "
            "messages were not read");
}

// Each topic holds its own copy of its schema: many channels of one large schema would make
// gigabytes of a small file.
TEST(McapBuilt, CopiesOfALargeSchemaBeyondTheBoundAreRefused) {
  std::string data = schema_record(1, "sensor_msgs/msg/Imu", std::string(std::size_t{1} << 20, '#'));
  for (int i = 1; i <= 300; ++i) data += channel_record(static_cast<std::uint16_t>(i), 1, "/t" + std::to_string(i));
  const std::string why = error_of(write_file("big_schema.mcap", with_summary(data, "")));
  EXPECT_NE(why.find("Channel at byte "), std::string::npos) << why;
  EXPECT_NE(why.find("take more than the 256 MiB allowed"), std::string::npos) << why;
}

TEST(McapBuilt, AnAttachmentWithAWrongCrcIsRefused) {
  const std::string fields = le(0, 8) + le(0, 8) + str("cal.yaml") + str("text/yaml") + le(2, 8) + "ok";
  const std::string good = record(0x09, fields + le(crc_of(fields), 4));
  std::string file = with_summary(good, "");
  EXPECT_NO_THROW(read_all(write_file("attachment.mcap", file)));
  file[file.find("ok")] = 'O';
  EXPECT_NE(error_of(write_file("attachment.mcap", file))
                .find("Attachment at byte " + std::to_string(kFirstRecord) + ": its data does not match its CRC-32"),
            std::string::npos);
}

// ---- the project's fixtures, written by Foxglove's @mcap/core (tests/fixtures/ros2) ----

fs::path fixture(const std::string& name) { return inswb::testsupport::source_dir() / "tests/fixtures/ros2" / name; }

#define INSWB_MCAP_FIXTURE_OR_SKIP(name)                                                     \
  if (!fs::exists(fixture(name))) {                                                          \
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true") FAIL() << name; \
    GTEST_SKIP() << "MCAP fixture not written yet: " << name;                                \
  }

const std::string kImu = "/imu|sensor_msgs/msg/Imu|cdr|ros2msg|";

TEST(McapFoxglove, TheThreeCompressionsGiveTheSameTopicsAndBytes) {
  for (const auto& [set, count] : {std::pair<std::string, int>{"accel", 421}, {"static", 600}}) {
    INSWB_MCAP_FIXTURE_OR_SKIP(set + "_zstd.mcap");
    const Read none = read_all(fixture(set + "_none.mcap"));
    EXPECT_EQ(none.topics, std::vector<std::string>{kImu + std::to_string(count)});
    ASSERT_EQ(none.payloads.size(), static_cast<std::size_t>(count));
    EXPECT_TRUE(std::is_sorted(none.times_ns.begin(), none.times_ns.end()));
    for (const std::string compression : {"lz4", "zstd"}) {
      SCOPED_TRACE(set + "_" + compression);
      const Read r = read_all(fixture(set + "_" + compression + ".mcap"));
      EXPECT_EQ(r.topics, none.topics);
      EXPECT_EQ(r.payloads, none.payloads);
      EXPECT_EQ(r.times_ns, none.times_ns);
      EXPECT_TRUE(r.notes.empty());
    }
  }
}

TEST(McapFoxglove, ChunkedUnchunkedWithoutIndexOrSummaryAgree) {
  INSWB_MCAP_FIXTURE_OR_SKIP("unchunked.mcap");
  const Read flat = read_all(fixture("unchunked.mcap"));
  EXPECT_EQ(flat.topics, std::vector<std::string>{kImu + "50"});
  ASSERT_EQ(flat.payloads.size(), 50u);
  EXPECT_EQ(flat.wheres[0].rfind("message record at byte ", 0), 0u) << flat.wheres[0];
  for (const std::string name : {"noindex.mcap", "nosummary.mcap"}) {
    SCOPED_TRACE(name);
    const Read r = read_all(fixture(name));
    // Without a summary, the counts are the scan's.
    EXPECT_EQ(r.topics, flat.topics);
    EXPECT_EQ(r.payloads, flat.payloads);
    EXPECT_EQ(r.times_ns, flat.times_ns);
    EXPECT_EQ(r.wheres[0].rfind("chunk at byte ", 0), 0u) << r.wheres[0];
    EXPECT_NE(r.wheres[0].find(": message record at byte "), std::string::npos) << r.wheres[0];
  }
}

TEST(McapFoxglove, SeveralTopicsAreListedWithTheirTypes) {
  INSWB_MCAP_FIXTURE_OR_SKIP("with_temp.mcap");
  EXPECT_EQ(read_all(fixture("two_imu.mcap")).topics,
            (std::vector<std::string>{kImu + "50", "/imu2|sensor_msgs/msg/Imu|cdr|ros2msg|25"}));
  const Read temp = read_all(fixture("with_temp.mcap"));
  EXPECT_EQ(temp.topics,
            (std::vector<std::string>{"/imu/temperature|sensor_msgs/msg/Temperature|cdr|ros2msg|11", kImu + "100"}));
  EXPECT_EQ(temp.payloads.size(), 111u);
  const auto source = open_mcap(fixture("with_string.mcap"));
  ASSERT_EQ(source->topics().size(), 2u);
  EXPECT_EQ(source->topics()[1].type, "std_msgs/msg/String");
  EXPECT_NE(source->topics()[0].schema.find("geometry_msgs/Vector3 angular_velocity"), std::string::npos);
}

// A recorder killed at any moment: every cut either reads a prefix of the messages, with the
// note, or is refused; nothing else escapes.
TEST(McapFoxglove, EveryTruncationReadsAPrefixWithTheNoteOrIsRefused) {
  INSWB_MCAP_FIXTURE_OR_SKIP("nosummary.mcap");
  for (const auto& [name, stride] :
       {std::pair<std::string, std::size_t>{"nosummary.mcap", 7}, {"accel_lz4.mcap", 61}, {"unchunked.mcap", 29}}) {
    const std::string whole = inswb::testsupport::slurp(fixture(name));
    const std::vector<std::string> all = read_all(fixture(name)).payloads;
    std::size_t prefixes = 0;
    for (std::size_t n = 0; n < whole.size(); n += stride) {
      SCOPED_TRACE(name + " cut at " + std::to_string(n));
      try {
        const Read r = read_all(write_file("cut_" + name, whole.substr(0, n)));
        ASSERT_LE(r.payloads.size(), all.size());
        EXPECT_TRUE(std::equal(r.payloads.begin(), r.payloads.end(), all.begin()));
        ASSERT_EQ(r.notes.size(), 1u);
        EXPECT_NE(r.notes[0].find(" bytes after it were dropped"), std::string::npos);
        ++prefixes;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cut_" + name), std::string::npos) << e.what();
      }
    }
    EXPECT_GT(prefixes, whole.size() / stride / 2) << name;
  }
}

TEST(McapFoxglove, AFlippedByteInAZstdChunkIsRefusedNamingTheChunk) {
  INSWB_MCAP_FIXTURE_OR_SKIP("accel_zstd.mcap");
  std::string bytes = inswb::testsupport::slurp(fixture("accel_zstd.mcap"));
  ASSERT_EQ(bytes[141], '\x06');  // the first chunk, after the magic, the Header (and nothing else)
  bytes[141 + 2000] ^= 0x01;
  const std::string why = error_of(write_file("flipped.mcap", bytes));
  EXPECT_NE(why.find("Chunk at byte 141: "), std::string::npos) << why;
}

}  // namespace
