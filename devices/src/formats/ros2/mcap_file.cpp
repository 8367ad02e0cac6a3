// An MCAP file's layout (mcap.dev/spec §File Structure, §Header, §Footer, §Data End, §Chunk): the
// mapping, the footer's placement, the data section's end and the pass over its records with
// their CRC. Written by hand because Debian 12 packages no MCAP library; liblz4, libzstd and
// zlib's crc32 are Debian's.
#include "mcap_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>

#include "decompress.hpp"

namespace inswb::detail::ros2::mcap {
namespace {

// How often the pass folds the bytes behind it into the data section's CRC and gives their pages
// back: a 1 GB file then stays resident by a few tens of MB, not by its size.
constexpr std::uint64_t kCrcStrideBytes = std::uint64_t{1} << 20;
constexpr std::uint64_t kReleaseStrideBytes = std::uint64_t{32} << 20;

}  // namespace

MappedFile::MappedFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), 0, 0, "is a directory, not an MCAP file");
  fd_ = ::open(path.c_str(), O_RDONLY);
  if (fd_ < 0) throw InputError(path.string(), 0, 0, "cannot open for reading");
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size > 0) {
    void* base = ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ, MAP_PRIVATE, fd_, 0);
    if (base == MAP_FAILED) {
      ::close(fd_);
      throw InputError(path.string(), 0, 0, "cannot memory-map the file");
    }
    ::madvise(base, static_cast<std::size_t>(size), MADV_SEQUENTIAL);
    base_ = static_cast<const char*>(base);
    size_ = static_cast<std::size_t>(size);
  }
}

MappedFile::~MappedFile() {
  if (base_) ::munmap(const_cast<char*>(base_), size_);
  ::close(fd_);
}

// MADV_DONTNEED on a private, never written mapping only forgets the pages: nothing is lost.
void MappedFile::release_before(std::uint64_t offset) const {
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t whole = static_cast<std::size_t>(offset) / page * page;
  if (base_ && whole > 0) ::madvise(const_cast<char*>(base_), whole, MADV_DONTNEED);
}

std::optional<LocatedFooter> read_footer(std::string_view bytes, std::uint64_t header_end, const Place& place) {
  const std::uint64_t tail_bytes = kRecordHeaderBytes + kFooterContentBytes + kMagic.size();
  if (bytes.size() < header_end + tail_bytes || bytes.substr(bytes.size() - kMagic.size()) != kMagic) return {};
  LocatedFooter at;
  at.offset = bytes.size() - tail_bytes;
  Record r;
  if (frame(bytes.substr(0, bytes.size() - kMagic.size()), at.offset, r) != Framing::kWhole || r.op != kFooter ||
      r.content.size() != kFooterContentBytes)
    refuse(place, kFooter, at.offset, "the file ends with MCAP's magic but not after a 20-byte Footer record");
  const Footer f = at.footer = parse_footer(r, place);
  const auto check_offset = [&](std::uint64_t offset, const char* field) {
    if (offset != 0 && (offset < header_end || offset > at.offset))
      refuse(place, kFooter, at.offset,
             std::string("its ") + field + " " + std::to_string(offset) + " lies outside the file's records (bytes " +
                 std::to_string(header_end) + " to " + std::to_string(at.offset) + ")");
  };
  check_offset(f.summary_start, "summary_start");
  check_offset(f.summary_offset_start, "summary_offset_start");
  if (f.summary_start != 0 && f.summary_offset_start != 0 && f.summary_offset_start < f.summary_start)
    refuse(place, kFooter, at.offset, "its summary offset section starts before its summary section");
  at.sections_start = f.summary_start ? f.summary_start : f.summary_offset_start ? f.summary_offset_start : at.offset;
  // The CRC covers the summary and summary offset sections, and the Footer up to the CRC itself.
  const std::uint64_t crc_bytes = at.offset + kRecordHeaderBytes + 8 + 8 - at.sections_start;
  if (f.summary_crc != 0 && crc32_of(bytes.substr(at.sections_start, crc_bytes)) != f.summary_crc)
    refuse(place, kFooter, at.offset, "the summary does not match the footer's summary_crc (corrupted?)");
  return at;
}

std::string_view chunk_records(const Record& r, const Chunk& c, const Place& place, std::string& buffer) {
  if (c.uncompressed_bytes > kMaxChunkBytes)
    refuse(place, r.op, r.offset,
           "its uncompressed_size " + std::to_string(c.uncompressed_bytes) + " is more than the " +
               std::to_string(kMaxChunkBytes) + " bytes this reader allows a chunk");
  std::string_view records = c.records;
  if (c.compression.empty()) {
    if (c.records.size() != c.uncompressed_bytes)
      refuse(place, r.op, r.offset,
             "its uncompressed records hold " + std::to_string(c.records.size()) +
                 " bytes, not its uncompressed_size " + std::to_string(c.uncompressed_bytes));
  } else {
    // mcap.dev/spec/registry §Compression formats: lz4 (the frame format) and zstd.
    if (c.compression != "lz4" && c.compression != "zstd")
      refuse(
          place, r.op, r.offset,
          "its compression '" + printable(c.compression) + "' is not supported (this reader knows lz4, zstd and none)");
    decompress(c.compression == "lz4" ? Compression::kLz4 : Compression::kZstd, c.records, c.uncompressed_bytes,
               kMaxChunkBytes, buffer, place.file, describe(place, r.op, r.offset));
    records = buffer;
  }
  if (c.uncompressed_crc != 0 && crc32_of(records) != c.uncompressed_crc)
    refuse(place, r.op, r.offset, "its records do not match their uncompressed_crc (the chunk is corrupted)");
  return records;
}

File::File(const std::filesystem::path& path) : file_(path), place_{path, {}, 0} {
  const std::string_view bytes = file_.bytes();
  if (bytes.substr(0, kMagic.size()) != kMagic) refuse_file("not an MCAP file (it does not start with MCAP's magic)");
  Record r;
  const Framing f = frame(bytes, kMagic.size(), r);
  if (f != Framing::kWhole) refuse(place_, kHeader, kMagic.size(), "the file ends inside its first record");
  if (r.op != kHeader) refuse(place_, r.op, r.offset, "the first record is not a Header (mcap.dev/spec §Header)");
  parse_header(r, place_);
  header_end_ = r.end();
  data_limit_ = bytes.size();
  footer_ = read_footer(bytes, header_end_, place_);
  if (footer_) {
    data_limit_ = footer_->sections_start;
    check_data_end();
  }
}

void File::walk_data(bool scanning, const std::function<void(const Record&)>& on_record,
                     const std::function<void(const std::string&)>& note) {
  const bool has_footer = footer_.has_value();
  const std::string_view data = file_.bytes().substr(0, static_cast<std::size_t>(data_limit_));
  std::uint32_t crc = scanning ? 0 : crc32_of(data.substr(0, static_cast<std::size_t>(header_end_)));
  std::uint64_t crc_done = header_end_, released = 0;
  Record r;
  for (std::uint64_t pos = header_end_;; pos = r.end()) {
    const Framing f = frame(data, pos, r);
    if (f == Framing::kAtEnd && has_footer) refuse_data_end(pos);  // the summary starts amid a data record
    if (f == Framing::kAtEnd) break;
    // Opcode 0 is no record's (§Records): the zeros a killed recorder may leave, or corruption.
    if ((f == Framing::kCut || r.op == 0 || r.op == kFooter) && !has_footer && scanning)
      return end_scan_short(pos, note);
    if (f == Framing::kCut)
      refuse(place_, r.op, pos, "runs past the end of the data section, byte " + std::to_string(data.size()));
    if (r.op == 0) refuse(place_, 0, pos, "opcode 0x00 is no record's (mcap.dev/spec §Records): corrupted?");
    if (r.offset - crc_done >= kCrcStrideBytes || r.op == kDataEnd) {
      if (!scanning) crc = crc32_of(data.substr(crc_done, r.offset - crc_done), crc);
      crc_done = r.offset;
      throw_if_cancelled();
      if (r.offset - released >= kReleaseStrideBytes) file_.release_before(released = r.offset);
    }
    if (r.op == kDataEnd) {
      // §Data End: the CRC of every byte before the record, the magic included; 0 means none.
      const std::uint32_t expected = parse_data_end(r, place_);
      if (!scanning && expected != 0 && expected != crc)
        refuse(place_, r.op, r.offset, "the data section does not match its data_section_crc (corrupted?)");
      if (scanning && !has_footer) return end_scan_short(r.end(), note);
      if (r.end() != data.size()) note_after_data_end(r, note);
      break;
    }
    on_record(r);
  }
  if (scanning && !has_footer) end_scan_short(data.size(), note);
}

void File::end_scan_short(std::uint64_t stop, const std::function<void(const std::string&)>& note) {
  data_limit_ = stop;
  note(
      "the file ends without its footer (the recorder was stopped?): read by a forward scan, as `mcap recover` "
      "would, up to its last whole record, which ends at byte " +
      std::to_string(stop) + "; " + std::to_string(file_.bytes().size() - stop) + " bytes after it were dropped");
}

// mcap.dev/spec §File Structure, §Data End: the data section ends with its Data End record where
// the footer says the next section starts. A summary_start inside the data section made the pass
// stop there: half the messages gone without a word. The 13 bytes before are looked at, not the
// data section framed (a page touched a record in an unchunked file); the pass confirms them.
void File::check_data_end() const {
  constexpr std::uint64_t kDataEndBytes = kRecordHeaderBytes + 4;
  Record r;
  if (data_limit_ >= header_end_ + kDataEndBytes &&
      frame(file_.bytes().substr(0, data_limit_), data_limit_ - kDataEndBytes, r) == Framing::kWhole &&
      r.op == kDataEnd)
    return;
  const RecordRun run = run_of_records(file_.bytes().substr(0, footer_->offset), header_end_, kDataEnd);
  if (!run.stop || run.end > data_limit_) refuse_data_end(header_end_);
  // An earlier Data End: the pass notes what lies after it.
}

// Searches for the Data End from `searched_from` to the footer, to say where it lies.
void File::refuse_data_end(std::uint64_t searched_from) const {
  const RecordRun run = run_of_records(file_.bytes().substr(0, footer_->offset), searched_from, kDataEnd);
  if (run.stop)
    refuse(place_, kFooter, footer_->offset,
           "the " + next_section() + " is said to start at byte " + std::to_string(data_limit_) +
               ", inside the data section, whose Data End record lies at byte " + std::to_string(run.stop->offset) +
               " (corrupted?)");
  refuse_file("the data section, from byte " + std::to_string(header_end_) + ", has no Data End record before the " +
              next_section() + " at byte " + std::to_string(data_limit_) + " (mcap.dev/spec §Data End): corrupted?");
}

// §File Structure: no record lies between the data section and the next. Records there (messages
// written after the Data End, a summary the footer does not point to) are in no section: not read.
void File::note_after_data_end(const Record& data_end, const std::function<void(const std::string&)>& note) const {
  const RecordRun run = run_of_records(file_.bytes().substr(0, data_limit_), data_end.end());
  std::string what = std::to_string(run.records) + " records, " + std::to_string(run.data_records) +
                     " of them Message or Chunk records";
  if (run.end != data_limit_) what += ", then " + std::to_string(data_limit_ - run.end) + " bytes of no record";
  note("bytes " + std::to_string(data_end.end()) + " to " + std::to_string(data_limit_) +
       ", after the Data End record at byte " + std::to_string(data_end.offset) + " and before the " + next_section() +
       ", lie in no section of the file (mcap.dev/spec §File Structure): they were not read (" + what + ")");
}

std::string File::next_section() const {
  const Footer f = footer_ ? footer_->footer : Footer{};  // zeros without a footer
  return f.summary_start ? "summary section" : f.summary_offset_start ? "summary offset section" : "footer";
}

void File::refuse_file(const std::string& why) const { throw InputError(place_.file.string(), 0, 0, why); }

}  // namespace inswb::detail::ros2::mcap
