// The MCAP storage (mcap.dev/spec, the ros2 profile): topics from the summary section when the
// footer points to one, else from a forward scan of the data section (inside chunks too), which
// also finds where a file cut short ends; messages by one forward pass in file order, one chunk
// decompressed at a time into a reused buffer. The file's layout and the data section's framing
// are mcap_file's, the records' fields mcap_records'. Written by hand because Debian 12 packages
// no MCAP library.
#include <algorithm>
#include <map>
#include <tuple>
#include <unordered_map>

#include "mcap_file.hpp"
#include "mcap_prefetch.hpp"
#include "mcap_records.hpp"
#include "message_source.hpp"

namespace inswb::detail::ros2 {
namespace {

using namespace mcap;  // NOLINT: the record kinds read as the spec names them

constexpr std::int32_t kNoTopic = -1;       // no Channel record seen for the id
constexpr std::int32_t kSkippedTopic = -2;  // a channel of the data section that the summary lacks
// The schemas and topics held. Every topic holds its own copy of its schema's text (a Topic is
// plain strings): 65536 channels of one 2.7 kB Imu schema take 180 MB, and of one 1 MB schema they
// would take 64 GB from a 4 MB file; schemas in compressed chunks are not bounded by the file.
constexpr std::uint64_t kMaxHeldBytes = std::uint64_t{256} << 20;
constexpr std::size_t kNamedSkippedChannels = 3;  // the skipped channels a note names; it counts the rest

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

  mcap::File file_;
  std::vector<Topic> topics_;
  std::unordered_map<std::uint16_t, SchemaInfo> schemas_;
  std::vector<std::int32_t> topic_of_channel_ = std::vector<std::int32_t>(65536, kNoTopic);
  // Channels of one topic, type and encoding are one topic to the reader: their index in topics_.
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> topic_index_;
  std::uint64_t held_bytes_ = 0;               // what schemas_ and topics_ hold, bounded by kMaxHeldBytes
  std::vector<std::string> skipped_channels_;  // "4 (/extra)": the first few the summary lacks
  std::uint64_t skipped_channel_count_ = 0;
  std::vector<std::string> notes_;
  ChunkPrefetcher prefetch_{file_.bytes(), file_.place()};  // a chunk decompressed while the one before is read
  std::uint64_t chunk_offset_ = 0;
  std::string_view chunk_records_;  // the records of the chunk being read (buffer or file)
};

McapSource::McapSource(const std::filesystem::path& path) : file_(path) {
  const std::optional<LocatedFooter>& at = file_.footer();
  if (!(at && at->footer.summary_start != 0 && read_summary())) {
    Pass scan;
    scan.scanning = true;
    walk_data(scan);
  }
}

// §Summary Section: the copies of the Schema and Channel records, and the Statistics. False when
// it lacks a Channel, or the Schema of one, and a scan must find them instead.
bool McapSource::read_summary() {
  const std::string_view bytes = file_.bytes();
  const Place& place = file_.place();
  const Footer& footer = file_.footer()->footer;  // the constructor's condition: there is a summary
  const std::uint64_t footer_offset = file_.footer()->offset;
  const std::uint64_t end = footer.summary_offset_start ? footer.summary_offset_start : footer_offset;
  const std::string_view summary = bytes.substr(0, end);
  std::vector<std::pair<std::uint16_t, std::uint64_t>> counts;
  bool whole = true, any_channel = false;
  Record r;
  for (std::uint64_t pos = footer.summary_start; pos < end; pos = r.end()) {
    if (frame(summary, pos, r) != Framing::kWhole)
      refuse(place, r.op, pos, "runs past the end of the summary section, byte " + std::to_string(end));
    if (r.op == kSchema) add_schema(r, place);
    if (r.op == kChannel) {
      any_channel = true;
      whole = add_channel(r, place, false) && whole;
    }
    if (r.op == kStatistics) counts = parse_statistics(r, place).channel_message_counts;
    check_record(r, place, bytes.size());
  }
  const std::string_view offsets = bytes.substr(0, footer_offset);
  for (std::uint64_t pos = end; footer.summary_offset_start != 0 && pos < footer_offset; pos = r.end()) {
    if (frame(offsets, pos, r) != Framing::kWhole) refuse(place, r.op, pos, "runs past the summary offset section");
    if (r.op != kSummaryOffset) continue;
    const SummaryOffset s = parse_summary_offset(r, place);
    if (s.group_start < footer.summary_start || s.group_start > end || s.group_length > end - s.group_start)
      refuse(place, r.op, pos, "its group lies outside the summary section");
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

// §Data Section: the file walks its records and checks their framing; this reads what they say.
void McapSource::walk_data(Pass& pass) {
  const Place& place = file_.place();
  const auto on_top_record = [&](const Record& r) {
    if (r.op == kChunk) {
      walk_chunk(r, pass);
    } else if (r.op == kSchema || r.op == kChannel || r.op == kMessage) {
      on_record(r, place, pass, r.offset);
    } else if (!pass.scanning) {
      check_record(r, place, file_.bytes().size());
    }
  };
  file_.walk_data(pass.scanning, on_top_record, [this](const std::string& note) { add_note(note); });
  if (!pass.scanning) note_skipped_channels();
}

// §Chunk: Schema, Channel and Message records, compressed or not.
void McapSource::walk_chunk(const Record& r, Pass& pass) {
  const std::string_view records = prefetch_.records_of(r);
  const Place place{file_.place().file, r.offset, records.size()};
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
