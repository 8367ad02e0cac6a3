// The framing of NovAtel OEM7 records. Binary long header: sync AA 44 12, header length (byte 3),
// message ID (4-5), message length (8-9); short header: sync AA 44 13, message length (byte 3),
// message ID (4-5), 12 bytes. A 4-byte CRC follows the body.
#include "novatel_records.hpp"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <inswb/devices/error.hpp>
#include <inswb/devices/novatel.hpp>

#include "text_scan.hpp"

namespace inswb::detail {
namespace {

constexpr std::size_t kMaxAsciiLine = 1 << 16;

bool is_sync(std::string_view d, std::size_t p) {
  return p + 2 < d.size() && static_cast<unsigned char>(d[p]) == 0xAA && static_cast<unsigned char>(d[p + 1]) == 0x44 &&
         (static_cast<unsigned char>(d[p + 2]) == 0x12 || static_cast<unsigned char>(d[p + 2]) == 0x13);
}

std::uint8_t nmea_checksum(std::string_view s) {
  std::uint8_t x = 0;
  for (const char c : s) x ^= static_cast<std::uint8_t>(c);
  return x;
}

}  // namespace

namespace {

// "NAME" + format letter + ',' after the sync character at `p` (ASCII: the letter is 'A'); NMEA
// names have no format letter.
bool name_then_comma(std::string_view d, std::size_t p, bool ascii) {
  std::size_t i = p + 1;
  while (i < d.size() && i - p <= 64 &&
         (std::isupper(static_cast<unsigned char>(d[i])) || std::isdigit(static_cast<unsigned char>(d[i]))))
    ++i;
  return i - p >= 3 && i < d.size() && d[i] == ',' && (!ascii || d[i - 1] == 'A');
}

}  // namespace

bool starts_novatel_record(std::string_view d, std::size_t p) {
  if (p >= d.size()) return false;
  if (is_sync(d, p)) return true;
  if (d[p] == '#' || d[p] == '%') return name_then_comma(d, p, true);
  return d[p] == '$' && name_then_comma(d, p, false);
}

bool looks_like_novatel(std::string_view head) {
  if (is_sync(head, 0)) return true;
  if (!head.empty() && head[0] != '$' && starts_novatel_record(head, 0)) return true;
  // A terminal capture: replies and prompts first. NovAtel when its first NovAtel (not NMEA)
  // record among the first few frames with a good CRC; a record cut by the end of the head ends
  // the look.
  NovatelScanner scanner(head, {});
  NovatelRecord r;
  try {
    for (int k = 0; k < 16 && scanner.next(r); ++k)
      if (r.kind != NovatelRecord::Kind::kNmea) return r.crc_ok;
  } catch (const InputError&) {
  }
  return false;
}

bool NovatelScanner::next(NovatelRecord& r) {
  for (;;) {
    while (pos_ < data_.size() && (data_[pos_] == '\n' || data_[pos_] == '\r' || data_[pos_] == ' '))
      number_ += data_[pos_++] == '\n';
    if (pos_ >= data_.size()) return false;
    if (starts_novatel_record(data_, pos_)) break;
    // Bytes that start no record: skipped up to the next byte that may, each line a number.
    if (skipped_ == 0) first_skipped_ = pos_;
    const std::size_t from = pos_;
    do {
      number_ += data_[pos_] == '\n';
      ++pos_;
    } while (pos_ < data_.size() && !starts_novatel_record(data_, pos_));
    skipped_ += pos_ - from;
  }
  r.number = ++number_;
  r.offset = pos_;
  r.header.clear();
  r.body.clear();
  r.name = {};
  r.message_id = 0;
  r.bytes = {};
  r.week = -1;
  r.seconds = 0.0;
  if (is_sync(data_, pos_)) {
    read_binary(r);
  } else {
    read_ascii(r);
  }
  return true;
}

void NovatelScanner::read_binary(NovatelRecord& r) {
  const std::string_view d = data_.substr(pos_);
  const bool shrt = static_cast<unsigned char>(d[2]) == 0x13;
  const std::size_t min_header = shrt ? 12 : 28;
  const std::string where = " (binary record at byte " + std::to_string(pos_) + ")";
  if (d.size() < min_header) fail(path_, r.number, 0, "truncated NovAtel binary header" + where);
  std::size_t header_len = min_header, body_len = 0;
  if (shrt) {
    body_len = static_cast<unsigned char>(d[3]);
  } else {
    header_len = static_cast<unsigned char>(d[3]);
    if (header_len < 28)
      fail(path_, r.number, 0, "NovAtel binary header length " + std::to_string(header_len) + " is below 28" + where);
    body_len = le<std::uint16_t>(d, 8);
  }
  const std::size_t total = header_len + body_len + 4;
  if (d.size() < total)
    fail(path_, r.number, 0,
         "truncated NovAtel binary record: " + std::to_string(total) + " bytes announced, " + std::to_string(d.size()) +
             " left in the file" + where);
  r.kind = shrt ? NovatelRecord::Kind::kBinaryShort : NovatelRecord::Kind::kBinary;
  r.message_id = le<std::uint16_t>(d, 4);
  r.bytes = d.substr(header_len, body_len);
  r.crc_ok = novatel_crc32(d.data(), header_len + body_len) == le<std::uint32_t>(d, header_len + body_len);
  r.week = le<std::uint16_t>(d, shrt ? 6 : 14);
  r.seconds = le<std::uint32_t>(d, shrt ? 8 : 16) * 1e-3;
  pos_ += total;
}

void NovatelScanner::read_ascii(NovatelRecord& r) {
  const std::size_t eol = data_.find('\n', pos_);
  std::string_view line = data_.substr(pos_, eol == std::string_view::npos ? std::string_view::npos : eol - pos_);
  pos_ = eol == std::string_view::npos ? data_.size() : eol + 1;
  if (line.size() > kMaxAsciiLine) fail(path_, r.number, 0, "line longer than 64 KiB: not a NovAtel ASCII log");
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  const char sync = line.front();
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos) fail(path_, r.number, 0, "no '*' before the checksum (truncated line?)");
  const std::string_view payload = line.substr(1, star - 1), crc_text = line.substr(star + 1);
  std::uint32_t crc = 0;
  if (sync == '$') {
    r.kind = NovatelRecord::Kind::kNmea;
    if (crc_text.size() != 2 || !parse_hex(crc_text, crc))
      fail(path_, r.number, static_cast<long>(star + 2),
           "NMEA checksum '" + quote(crc_text) + "' is not two hex digits");
    r.crc_ok = nmea_checksum(payload) == crc;
    split_delimited(payload, ',', r.body);
    r.name = r.body.front().text;
    r.body.erase(r.body.begin());
    return;
  }
  r.kind = sync == '%' ? NovatelRecord::Kind::kAsciiShort : NovatelRecord::Kind::kAscii;
  if (crc_text.size() != 8 || !parse_hex(crc_text, crc))
    fail(path_, r.number, static_cast<long>(star + 2),
         "CRC '" + quote(crc_text) + "' is not eight hex digits (truncated line?)");
  r.crc_ok = novatel_crc32(payload.data(), payload.size()) == crc;
  const std::size_t semi = payload.find(';');
  if (semi == std::string_view::npos) fail(path_, r.number, 0, "no ';' between the NovAtel header and the body");
  split_delimited(payload.substr(0, semi), ',', r.header);
  split_delimited(payload.substr(semi + 1), ',', r.body);
  r.name = r.header.front().text;
  r.header.erase(r.header.begin());
  const std::size_t at = r.kind == NovatelRecord::Kind::kAsciiShort ? 0 : 4;
  long long week = 0;
  if (r.header.size() >= at + 2 && parse_integer(r.header[at].text, week) &&
      parse_double(r.header[at + 1].text, r.seconds))
    r.week = week;
  if (r.name.size() < 2 || r.name.back() != 'A')
    fail(path_, r.number, 2, "'" + quote(r.name) + "' is not an ASCII log name (NAME followed by A)");
  r.name.remove_suffix(1);
}

}  // namespace inswb::detail
