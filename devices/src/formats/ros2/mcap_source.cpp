// The MCAP storage (mcap.dev/spec, the ros2 profile): topics from the summary section when the
// footer points to one, else from a forward scan of the data section (inside chunks too), which
// also finds where a file cut short ends; messages by one forward pass in file order, one chunk
// decompressed at a time into a reused buffer. Written by hand because Debian 12 packages no MCAP
// library; liblz4, libzstd and zlib's crc32 are Debian's.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <map>
#include <tuple>
#include <unordered_map>

#include "mcap_records.hpp"
#include "message_source.hpp"

namespace inswb::detail::ros2 {
namespace {

using namespace mcap;  // NOLINT: the record kinds read as the spec names them

// How often the pass folds the bytes behind it into the data section's CRC and gives their pages
// back: a 1 GB file then stays resident by a few tens of MB, not by its size.
constexpr std::uint64_t kCrcStrideBytes = std::uint64_t{1} << 20;
constexpr std::uint64_t kReleaseStrideBytes = std::uint64_t{32} << 20;
constexpr std::int32_t kNoTopic = -1;       // no Channel record seen for the id
constexpr std::int32_t kSkippedTopic = -2;  // a channel of the data section that the summary lacks
// The schemas and topics held. Every topic holds its own copy of its schema's text (a Topic is
// plain strings): 65536 channels of one 2.7 kB Imu schema take 180 MB, and of one 1 MB schema they
// would take 64 GB from a 4 MB file; schemas in compressed chunks are not bounded by the file.
constexpr std::uint64_t kMaxHeldBytes = std::uint64_t{256} << 20;
constexpr std::size_t kNamedSkippedChannels = 3;  // the skipped channels a note names; it counts the rest

// The file mapped read-only; pages behind the pass are dropped (MADV_DONTNEED on a private,
// never written mapping only forgets them: a later access reads the file again).
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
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
  ~MappedFile() {
    if (base_) ::munmap(const_cast<char*>(base_), size_);
    ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view bytes() const { return {base_ ? base_ : "", size_}; }
  void release_before(std::uint64_t offset) const {
    const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const std::size_t whole = static_cast<std::size_t>(offset) / page * page;
    if (base_ && whole > 0) ::madvise(const_cast<char*>(base_), whole, MADV_DONTNEED);
  }

 private:
  int fd_ = -1;
  const char* base_ = nullptr;
  std::size_t size_ = 0;
};

struct SchemaInfo {
  std::string name, encoding, data;
};

class McapSource final : public MessageSource {
 public:
  explicit McapSource(const std::filesystem::path& path);
  const std::vector<Topic>& topics() const override { return topics_; }
  void read(const std::vector<std::size_t>& wanted, const std::function<void(const ros2::Message&)>& visit) override;
  std::string where(const ros2::Message& m) const override;
  std::vector<std::string> notes() const override { return notes_; }

 private:
  // One pass over the data section: the pre-scan (schemas, channels, counts, where a file cut
  // short ends) or the reading (messages handed over, CRCs checked).
  struct Pass {
    bool scanning = false;
    std::vector<char> wanted;  // by topic index
    const std::function<void(const ros2::Message&)>* visit = nullptr;
  };

  bool read_summary();
  void walk_data(Pass& pass);
  void walk_chunk(const Record& r, Pass& pass);
  void on_record(const Record& r, const Place& place, Pass& pass, std::uint64_t position);
  void add_schema(const Record& r, const Place& place);
  bool add_channel(const Record& r, const Place& place, bool scanning);
  void add_note(const std::string& note);
  void hold(std::uint64_t bytes, const Record& r, const Place& place);
  void note_skipped_channels();
  void forget_topics();
  void end_scan_short(std::uint64_t stop);
  void check_data_end() const;
  [[noreturn]] void refuse_data_end(std::uint64_t searched_from) const;
  void note_after_data_end(const Record& data_end);
  std::string next_section() const;
  [[noreturn]] void refuse_file(const std::string& why) const { throw InputError(path_.string(), 0, 0, why); }

  std::filesystem::path path_;
  MappedFile file_;
  Place place_;  // the file's records (not a chunk's)
  std::vector<Topic> topics_;
  std::unordered_map<std::uint16_t, SchemaInfo> schemas_;
  std::vector<std::int32_t> topic_of_channel_ = std::vector<std::int32_t>(65536, kNoTopic);
  // Channels of one topic, type and encoding are one topic to the reader: their index in topics_.
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> topic_index_;
  std::uint64_t held_bytes_ = 0;               // what schemas_ and topics_ hold, bounded by kMaxHeldBytes
  std::vector<std::string> skipped_channels_;  // "4 (/extra)": the first few the summary lacks
  std::uint64_t skipped_channel_count_ = 0;
  std::vector<std::string> notes_;
  std::uint64_t header_end_ = 0;
  std::uint64_t data_limit_ = 0;  // the data section's records lie before this offset
  Footer footer_;
  std::uint64_t footer_offset_ = 0;
  bool has_footer_ = false;
  std::string chunk_buffer_;  // the decompressed records of the chunk being read, reused
  std::uint64_t chunk_offset_ = 0;
  std::string_view chunk_records_;  // the records of the chunk being read (buffer or file)
};

McapSource::McapSource(const std::filesystem::path& path) : path_(path), file_(path), place_{path, {}, 0} {
  const std::string_view bytes = file_.bytes();
  if (bytes.substr(0, kMagic.size()) != kMagic) refuse_file("not an MCAP file (it does not start with MCAP's magic)");
  Record r;
  const Framing f = frame(bytes, kMagic.size(), r);
  if (f != Framing::kWhole) refuse(place_, kHeader, kMagic.size(), "the file ends inside its first record");
  if (r.op != kHeader) refuse(place_, r.op, r.offset, "the first record is not a Header (mcap.dev/spec §Header)");
  parse_header(r, place_);
  header_end_ = r.end();
  data_limit_ = bytes.size();
  if (const auto at = read_footer(bytes, header_end_, place_)) {
    footer_ = at->footer;
    footer_offset_ = at->offset;
    data_limit_ = at->sections_start;
    has_footer_ = true;
    check_data_end();
  }
  if (!(has_footer_ && footer_.summary_start != 0 && read_summary())) {
    Pass scan;
    scan.scanning = true;
    walk_data(scan);
  }
}

// §Summary Section: the copies of the Schema and Channel records, and the Statistics. False when
// it lacks a Channel, or the Schema of one, and a scan must find them instead.
bool McapSource::read_summary() {
  const std::string_view bytes = file_.bytes();
  const std::uint64_t end = footer_.summary_offset_start ? footer_.summary_offset_start : footer_offset_;
  const std::string_view summary = bytes.substr(0, end);
  std::vector<std::pair<std::uint16_t, std::uint64_t>> counts;
  bool whole = true, any_channel = false;
  Record r;
  for (std::uint64_t pos = footer_.summary_start; pos < end; pos = r.end()) {
    if (frame(summary, pos, r) != Framing::kWhole)
      refuse(place_, r.op, pos, "runs past the end of the summary section, byte " + std::to_string(end));
    if (r.op == kSchema) add_schema(r, place_);
    if (r.op == kChannel) {
      any_channel = true;
      whole = add_channel(r, place_, false) && whole;
    }
    if (r.op == kStatistics) counts = parse_statistics(r, place_).channel_message_counts;
    check_record(r, place_, bytes.size());
  }
  const std::string_view offsets = bytes.substr(0, footer_offset_);
  for (std::uint64_t pos = end; footer_.summary_offset_start != 0 && pos < footer_offset_; pos = r.end()) {
    if (frame(offsets, pos, r) != Framing::kWhole) refuse(place_, r.op, pos, "runs past the summary offset section");
    if (r.op != kSummaryOffset) continue;
    const SummaryOffset s = parse_summary_offset(r, place_);
    if (s.group_start < footer_.summary_start || s.group_start > end || s.group_length > end - s.group_start)
      refuse(place_, r.op, pos, "its group lies outside the summary section");
  }
  if (!whole || !any_channel) {
    forget_topics();
    return false;
  }
  for (const auto& [channel, count] : counts)
    if (topic_of_channel_[channel] >= 0)
      topics_[static_cast<std::size_t>(topic_of_channel_[channel])].message_count += count;
  return true;
}

// §Data Section, in file order. A record cut short ends the scan of a file without its footer
// (the recorder was killed: what `mcap recover` reads); in a whole file it is an error.
void McapSource::walk_data(Pass& pass) {
  const std::string_view data = file_.bytes().substr(0, static_cast<std::size_t>(data_limit_));
  std::uint32_t crc = pass.scanning ? 0 : crc32_of(data.substr(0, static_cast<std::size_t>(header_end_)));
  std::uint64_t crc_done = header_end_, released = 0;
  Record r;
  for (std::uint64_t pos = header_end_;; pos = r.end()) {
    const Framing f = frame(data, pos, r);
    if (f == Framing::kAtEnd && has_footer_) refuse_data_end(pos);  // the summary starts amid a data record
    if (f == Framing::kAtEnd) break;
    // Opcode 0 is no record's (§Records): the zeros a killed recorder may leave, or corruption.
    if ((f == Framing::kCut || r.op == 0 || r.op == kFooter) && !has_footer_ && pass.scanning)
      return end_scan_short(pos);
    if (f == Framing::kCut)
      refuse(place_, r.op, pos, "runs past the end of the data section, byte " + std::to_string(data.size()));
    if (r.op == 0) refuse(place_, 0, pos, "opcode 0x00 is no record's (mcap.dev/spec §Records): corrupted?");
    if (r.offset - crc_done >= kCrcStrideBytes || r.op == kDataEnd) {
      if (!pass.scanning) crc = crc32_of(data.substr(crc_done, r.offset - crc_done), crc);
      crc_done = r.offset;
      throw_if_cancelled();
      if (r.offset - released >= kReleaseStrideBytes) file_.release_before(released = r.offset);
    }
    if (r.op == kDataEnd) {
      // §Data End: the CRC of every byte before the record, the magic included; 0 means none.
      const std::uint32_t expected = parse_data_end(r, place_);
      if (!pass.scanning && expected != 0 && expected != crc)
        refuse(place_, r.op, r.offset, "the data section does not match its data_section_crc (corrupted?)");
      if (pass.scanning && !has_footer_) return end_scan_short(r.end());
      if (r.end() != data.size()) note_after_data_end(r);
      break;
    }
    if (r.op == kChunk) {
      walk_chunk(r, pass);
    } else if (r.op == kSchema || r.op == kChannel || r.op == kMessage) {
      on_record(r, place_, pass, r.offset);
    } else if (!pass.scanning) {
      check_record(r, place_, file_.bytes().size());
    }
  }
  if (pass.scanning && !has_footer_) end_scan_short(data.size());
  if (!pass.scanning) note_skipped_channels();
}

void McapSource::end_scan_short(std::uint64_t stop) {
  data_limit_ = stop;
  add_note(
      "the file ends without its footer (the recorder was stopped?): read by a forward scan, as `mcap recover` "
      "would, up to its last whole record, which ends at byte " +
      std::to_string(stop) + "; " + std::to_string(file_.bytes().size() - stop) + " bytes after it were dropped");
}

// mcap.dev/spec §File Structure, §Data End: the data section ends with its Data End record where
// the footer says the next section starts. A summary_start inside the data section made the pass
// stop there: half the messages gone without a word. The 13 bytes before are looked at, not the
// data section framed (a page touched a record in an unchunked file); the pass confirms them.
void McapSource::check_data_end() const {
  constexpr std::uint64_t kDataEndBytes = kRecordHeaderBytes + 4;
  Record r;
  if (data_limit_ >= header_end_ + kDataEndBytes &&
      frame(file_.bytes().substr(0, data_limit_), data_limit_ - kDataEndBytes, r) == Framing::kWhole &&
      r.op == kDataEnd)
    return;
  const RecordRun run = run_of_records(file_.bytes().substr(0, footer_offset_), header_end_, kDataEnd);
  if (!run.stop || run.end > data_limit_) refuse_data_end(header_end_);
  // An earlier Data End: the pass notes what lies after it.
}

// Searches for the Data End from `searched_from` to the footer, to say where it lies.
void McapSource::refuse_data_end(std::uint64_t searched_from) const {
  const RecordRun run = run_of_records(file_.bytes().substr(0, footer_offset_), searched_from, kDataEnd);
  if (run.stop)
    refuse(place_, kFooter, footer_offset_,
           "the " + next_section() + " is said to start at byte " + std::to_string(data_limit_) +
               ", inside the data section, whose Data End record lies at byte " + std::to_string(run.stop->offset) +
               " (corrupted?)");
  refuse_file("the data section, from byte " + std::to_string(header_end_) + ", has no Data End record before the " +
              next_section() + " at byte " + std::to_string(data_limit_) + " (mcap.dev/spec §Data End): corrupted?");
}

// §File Structure: no record lies between the data section and the next. Records there (messages
// written after the Data End, a summary the footer does not point to) are in no section: not read.
void McapSource::note_after_data_end(const Record& data_end) {
  const RecordRun run = run_of_records(file_.bytes().substr(0, data_limit_), data_end.end());
  std::string what = std::to_string(run.records) + " records, " + std::to_string(run.data_records) +
                     " of them Message or Chunk records";
  if (run.end != data_limit_) what += ", then " + std::to_string(data_limit_ - run.end) + " bytes of no record";
  add_note("bytes " + std::to_string(data_end.end()) + " to " + std::to_string(data_limit_) +
           ", after the Data End record at byte " + std::to_string(data_end.offset) + " and before the " +
           next_section() + ", lie in no section of the file (mcap.dev/spec §File Structure): they were not read (" +
           what + ")");
}

std::string McapSource::next_section() const {
  return footer_.summary_start ? "summary section" : footer_.summary_offset_start ? "summary offset section" : "footer";
}

// §Chunk: Schema, Channel and Message records, compressed or not.
void McapSource::walk_chunk(const Record& r, Pass& pass) {
  const Chunk c = parse_chunk(r, place_);
  const std::string_view records = chunk_records(r, c, place_, chunk_buffer_);
  const Place place{path_, r.offset, records.size()};
  chunk_offset_ = r.offset;
  chunk_records_ = records;
  Record inner;
  for (std::uint64_t pos = 0; pos < records.size(); pos = inner.end()) {
    if (frame(records, pos, inner) != Framing::kWhole)
      refuse(place, inner.op, pos, "runs past the end of the chunk's records");
    on_record(inner, place, pass, r.offset);
  }
}

void McapSource::on_record(const Record& r, const Place& place, Pass& pass, std::uint64_t position) {
  if (r.op == kSchema) {
    if (pass.scanning) add_schema(r, place);
    if (!pass.scanning) parse_schema(r, place);
  } else if (r.op == kChannel && pass.scanning) {
    add_channel(r, place, true);
  } else if (r.op == kChannel) {
    const Channel c = parse_channel(r, place);
    if (topic_of_channel_[c.id] == kNoTopic) {
      topic_of_channel_[c.id] = kSkippedTopic;
      if (skipped_channels_.size() < kNamedSkippedChannels)
        skipped_channels_.push_back(std::to_string(c.id) + " (" + printable(c.topic) + ")");
      ++skipped_channel_count_;
    }
  } else if (r.op == kMessage) {
    const mcap::Message m = parse_message(r, place);
    const std::int32_t topic = topic_of_channel_[m.channel_id];
    if (topic == kNoTopic)
      refuse(
          place, r.op, r.offset,
          "its channel " + std::to_string(m.channel_id) + " has no Channel record before it (mcap.dev/spec §Channel)");
    if (topic == kSkippedTopic) return;
    const auto t = static_cast<std::size_t>(topic);
    if (pass.scanning) {
      ++topics_[t].message_count;
    } else if (pass.wanted[t]) {
      (*pass.visit)(ros2::Message{t, static_cast<std::int64_t>(m.log_time_ns), m.data, 0, position});
    }
  }
}

void McapSource::add_schema(const Record& r, const Place& place) {
  const Schema s = parse_schema(r, place);
  // §Schema: id 0 is invalid and ignored; copies of a schema are identical.
  if (s.id == 0 || schemas_.count(s.id)) return;
  hold(sizeof(SchemaInfo) + s.name.size() + s.encoding.size() + s.data.size(), r, place);
  schemas_.try_emplace(s.id, SchemaInfo{std::string(s.name), std::string(s.encoding), std::string(s.data)});
}

// Counts what is about to be copied, before the copy.
void McapSource::hold(std::uint64_t bytes, const Record& r, const Place& place) {
  held_bytes_ += bytes;
  if (held_bytes_ > kMaxHeldBytes)
    refuse(place, r.op, r.offset,
           "the schemas and topics up to this record, each topic with its copy of its schema, take more than the " +
               std::to_string(kMaxHeldBytes >> 20) + " MiB allowed");
}

bool McapSource::add_channel(const Record& r, const Place& place, bool scanning) {
  const Channel c = parse_channel(r, place);
  if (topic_of_channel_[c.id] != kNoTopic) return true;  // a copy (§Channel: copies are identical)
  const SchemaInfo* schema = nullptr;
  if (c.schema_id != 0) {  // §Channel: schema_id 0 means the channel has no schema
    const auto it = schemas_.find(c.schema_id);
    if (it == schemas_.end() && !scanning) return false;
    if (it == schemas_.end())
      refuse(place, r.op, r.offset,
             "its schema " + std::to_string(c.schema_id) + " has no Schema record before it (mcap.dev/spec §Schema)");
    schema = &it->second;
  }
  const std::string type = schema ? schema->name : std::string();
  const auto [at, added] = topic_index_.try_emplace(
      std::make_tuple(std::string(c.topic), type, std::string(c.message_encoding)), topics_.size());
  if (added) {
    hold(sizeof(Topic) + c.topic.size() + type.size() + c.message_encoding.size() +
             (schema ? schema->encoding.size() + schema->data.size() : 0),
         r, place);
    Topic topic;
    topic.name = c.topic;
    topic.type = type;
    topic.encoding = c.message_encoding;
    if (schema) {
      topic.schema_encoding = schema->encoding;
      topic.schema = schema->data;
    }
    topics_.push_back(std::move(topic));
  }
  topic_of_channel_[c.id] = static_cast<std::int32_t>(at->second);
  return true;
}

void McapSource::forget_topics() {
  topics_.clear();
  topic_index_.clear();
  held_bytes_ = 0;
  schemas_.clear();
  std::fill(topic_of_channel_.begin(), topic_of_channel_.end(), kNoTopic);
}

// One note for all the channels the summary lacks: a file may have thousands.
void McapSource::note_skipped_channels() {
  if (skipped_channel_count_ == 0) return;
  std::string named;
  for (const std::string& c : skipped_channels_) named += (named.empty() ? "" : ", ") + c;
  if (skipped_channel_count_ == 1) {
    add_note("channel " + named + " is in the data section but not in the summary: its messages were not read");
  } else {
    const bool more = skipped_channel_count_ > skipped_channels_.size();
    add_note(std::to_string(skipped_channel_count_) + " channels (" + named + (more ? ", ..." : "") +
             ") are in the data section but not in the summary: their messages were not read");
  }
}

void McapSource::add_note(const std::string& note) {
  if (std::find(notes_.begin(), notes_.end(), note) == notes_.end()) notes_.push_back(note);
}

void McapSource::read(const std::vector<std::size_t>& wanted, const std::function<void(const ros2::Message&)>& visit) {
  Pass pass;
  pass.wanted.assign(topics_.size(), 0);
  for (const std::size_t t : wanted)
    if (t < topics_.size()) pass.wanted[t] = 1;
  pass.visit = &visit;
  walk_data(pass);
}

std::string McapSource::where(const ros2::Message& m) const {
  const std::string_view bytes = file_.bytes();
  if (m.position >= bytes.size() || static_cast<std::uint8_t>(bytes[m.position]) != kChunk)
    return "message record at byte " + std::to_string(m.position);
  std::string at = "chunk at byte " + std::to_string(m.position);
  // The message's data lies in the chunk being read: its record starts the record's prefix before.
  const auto data = reinterpret_cast<std::uintptr_t>(m.data.data());
  const auto from = reinterpret_cast<std::uintptr_t>(chunk_records_.data());
  const std::uint64_t prefix = kRecordHeaderBytes + kMessagePrefixBytes;
  if (m.position == chunk_offset_ && data >= from + prefix && data - from <= chunk_records_.size())
    at += ": message record at byte " + std::to_string(data - from - prefix) + " of its " +
          std::to_string(chunk_records_.size()) + " decompressed bytes";
  return at;
}

}  // namespace

std::unique_ptr<MessageSource> open_mcap(const std::filesystem::path& path) {
  return std::make_unique<McapSource>(path);
}

}  // namespace inswb::detail::ros2
