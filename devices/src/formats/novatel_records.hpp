#pragma once
// Private: the records of a NovAtel OEM7 stream (ASCII "#…A"/"%…A", NMEA "$…", binary long and
// short headers), one at a time, each with its CRC checked. OEM7 Commands and Logs Reference:
// "ASCII", "Binary", "Description of ASCII and Binary Logs with Short Headers", "32-Bit CRC".
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

#include "text_scan.hpp"

namespace inswb::detail {

struct NovatelRecord {
  enum class Kind { kAscii, kAsciiShort, kNmea, kBinary, kBinaryShort };
  Kind kind = Kind::kAscii;
  long number = 0;         // 1-based record number (a line of an ASCII file)
  std::size_t offset = 0;  // byte offset of its first byte
  bool crc_ok = false;
  std::int64_t week = -1;  // the header's GPS week and seconds (−1: not given)
  double seconds = 0.0;
  // ASCII and NMEA: the log name without its format letter ("RAWIMUSX", "GPGGA"), the header
  // fields (after the name) and the body fields.
  std::string_view name;
  std::vector<FieldRef> header, body;  // columns count from the payload, not the line
  // Binary: the message ID and the body bytes.
  int message_id = 0;
  std::string_view bytes;
  bool is_binary() const { return kind == Kind::kBinary || kind == Kind::kBinaryShort; }
};

/// Message IDs of the binary logs inswb reads.
inline constexpr int kRawImu = 268, kRawImuS = 325, kRawImuX = 1461, kRawImuSX = 1462;
inline constexpr int kBestPos = 42, kInsPvaX = 1465;

/// The records of `data`, in order. Bytes between records that start none (a receiver's replies
/// to commands such as `<OK`, `[COM1]` prompts, another protocol's bytes) are skipped and counted,
/// as NovAtel's own decoder skips them; a record once started must be whole: InputError on a
/// truncated record or an ASCII line cut before its CRC. A bad CRC is not thrown but flagged
/// (crc_ok false), for the caller to report. Records are numbered by line in an ASCII file (a
/// skipped line or a blank one keeps its number), by record in a binary one.
class NovatelScanner {
 public:
  NovatelScanner(std::string_view data, std::filesystem::path path) : data_(data), path_(std::move(path)) {}
  bool next(NovatelRecord& record);
  /// Bytes skipped so far between records, and the offset of the first of them.
  std::size_t skipped_bytes() const { return skipped_; }
  std::size_t first_skipped_offset() const { return first_skipped_; }

 private:
  void read_binary(NovatelRecord& r);
  void read_ascii(NovatelRecord& r);
  std::string_view data_;
  std::filesystem::path path_;
  std::size_t pos_ = 0;
  long number_ = 0;
  std::size_t skipped_ = 0, first_skipped_ = 0;
};

/// Whether a record starts at `data[p]`: the binary sync AA 44 12/13, an ASCII header "#NAMEA,"
/// or "%NAMEA,", or an NMEA sentence "$GPGGA,".
bool starts_novatel_record(std::string_view data, std::size_t p);

/// True when `head` starts like a NovAtel stream (binary sync, or an ASCII log line "#NAMEA," /
/// "%NAMEA,"), or when, after bytes that start no record (a terminal capture's replies and
/// prompts), its first NovAtel record has a good CRC.
bool looks_like_novatel(std::string_view head);

/// Little-endian field readers of a binary body (the caller checks the size first).
template <typename T>
T le(std::string_view bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

}  // namespace inswb::detail
