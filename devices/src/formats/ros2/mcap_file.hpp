#pragma once
// Private: an MCAP file's layout (mcap.dev/spec §File Structure): the file mapped, its magic and
// Header checked, its Footer located, its data section placed and walked record by record with
// the data section's CRC, and a chunk's records decompressed. What the records say (schemas,
// channels, messages, the summary) is mcap_source.cpp's; the framing and the fields of each
// record kind are mcap_records'.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "mcap_records.hpp"

namespace inswb::detail::ros2::mcap {

/// The most a chunk may decompress to: a bound of ours against a lying uncompressed_size.
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

/// The file mapped read-only, so that a pass reads it without a copy and a chunk's records are
/// views into it.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view bytes() const { return {base_ ? base_ : "", size_}; }
  /// Gives back the whole pages before `offset`; a later access reads the file again.
  void release_before(std::uint64_t offset) const;

 private:
  int fd_ = -1;
  const char* base_ = nullptr;
  std::size_t size_ = 0;
};

/// A Footer found where §Footer puts it: the last record, before the closing magic.
struct LocatedFooter {
  Footer footer;
  std::uint64_t offset = 0;          // of the Footer record
  std::uint64_t sections_start = 0;  // where the summary (or summary offset) sections start, else the Footer
};
/// The Footer, its offsets checked against the file and its summary_crc when not 0; none when the
/// file does not end with the magic (a file cut short). A magic after no Footer is refused.
std::optional<LocatedFooter> read_footer(std::string_view bytes, std::uint64_t header_end, const Place& place);

/// §Chunk: the records of a chunk, decompressed into `buffer` (in place when uncompressed), their
/// size bounded (kMaxChunkBytes) and equal to uncompressed_size, their uncompressed_crc checked
/// when not 0. Compressions other than "", "lz4" and "zstd" are refused by name.
std::string_view chunk_records(const Record& r, const Chunk& c, const Place& place, std::string& buffer);

/// An MCAP file opened: mapped, its magic and Header checked, its Footer (when it has one) read,
/// and its data section checked to end with its Data End record where the footer says the next
/// section starts. Errors are InputError "file: record/offset: what and why".
class File {
 public:
  explicit File(const std::filesystem::path& path);
  std::string_view bytes() const { return file_.bytes(); }
  const Place& place() const { return place_; }  // the file's records (not a chunk's)
  /// None when the file was cut short (no closing magic): its data section is then scanned.
  const std::optional<LocatedFooter>& footer() const { return footer_; }

  /// §Data Section, in file order: `on_record` for each of its top-level records before the Data
  /// End (chunks not entered). A record cut short ends the scan of a file without its footer (the
  /// recorder was killed: what `mcap recover` reads) and bounds the data section from then on; in
  /// a whole file it is an error. When not `scanning` the data section's CRC is checked. `note`
  /// receives what had to be assumed.
  void walk_data(bool scanning, const std::function<void(const Record&)>& on_record,
                 const std::function<void(const std::string&)>& note);

 private:
  void check_data_end() const;
  [[noreturn]] void refuse_data_end(std::uint64_t searched_from) const;
  void note_after_data_end(const Record& data_end, const std::function<void(const std::string&)>& note) const;
  void end_scan_short(std::uint64_t stop, const std::function<void(const std::string&)>& note);
  std::string next_section() const;
  [[noreturn]] void refuse_file(const std::string& why) const;

  MappedFile file_;
  Place place_;
  std::uint64_t header_end_ = 0;
  std::uint64_t data_limit_ = 0;  // the data section's records lie before this offset
  std::optional<LocatedFooter> footer_;
};

}  // namespace inswb::detail::ros2::mcap
