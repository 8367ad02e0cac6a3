// rosbag2 bags without ROS: a bag folder (metadata.yaml and the files it lists, sqlite3 or mcap
// storage, zstd file or message compression) or a lone .db3, as one MessageSource. The files are
// read in metadata.yaml's order (rosbag2_metadata.cpp), one open at a time (a day split by the
// minute is 1 440 files: a handle each would pass the usual limit of 1 024), their topics merged by
// name; compression is rosbag2_compression's zstd (RFC 8878): a FILE bag's file streamed to a
// temporary copy when its turn comes (Rosbag2Copy), removed once it is read, a MESSAGE bag's data
// decompressed message by message. One .db3 is rosbag2_sqlite.cpp's, an mcap-storage file mcap_source.cpp's.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <optional>
#include <unordered_map>
#include <utility>

#include "decompress.hpp"
#include "message_source.hpp"
#include "rosbag2_copy.hpp"
#include "rosbag2_metadata.hpp"
#include "rosbag2_sqlite.hpp"

namespace inswb::detail::ros2 {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kNoTopic = static_cast<std::size_t>(-1);  // a file's topic that metadata.yaml omits

[[noreturn]] void refuse(const fs::path& file, const std::string& why) { throw InputError(file.string(), 0, 0, why); }

std::string head_of(const fs::path& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, std::string("cannot open the file: ") + std::strerror(errno));
  std::string head(bytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(bytes));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// ---------------------------------------------------------------------------------------------
// The bag: its files in order, one open at a time, their topics merged by name.

struct Part {
  std::string name;                // as listed: "bag_0.db3", "bag_0.db3.zstd"
  fs::path path;                   // the listed file
  std::string storage;             // "sqlite3", "mcap"; "" until a lone file is looked at
  std::vector<std::string> notes;  // of its last opening and reading, the part's name in front
};

struct OpenPart {
  std::uint32_t file = 0;
  std::unique_ptr<Rosbag2Copy> copy;      // FILE compression: the decompressed file
  std::unique_ptr<MessageSource> source;  // after `copy`: closed before the copy is removed
  std::vector<std::size_t> bag_topic;     // the part's topic index -> the bag's, or kNoTopic
};

// An error of open_mcap about a decompressed copy names the listed file instead.
template <class F>
auto naming_listed_file(const fs::path& listed, const Rosbag2Copy* copy, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!copy || e.file() != copy->path().string()) throw;
    throw InputError(listed.string(), e.line(), e.column(), "decompressed: " + e.reason());
  }
}

OpenPart open_part(std::uint32_t file, Part& p, bool count) {
  OpenPart o;
  o.file = file;
  p.notes.clear();
  fs::path readable = p.path;
  if (starts_with(head_of(p.path, kZstdMagic.size()), kZstdMagic)) {
    o.copy = std::make_unique<Rosbag2Copy>(p.path);
    readable = o.copy->path();
  }
  if (p.storage.empty()) p.storage = starts_with(head_of(readable, kMcapMagic.size()), kMcapMagic) ? "mcap" : "sqlite3";
  if (p.storage == "mcap") {
    o.source = naming_listed_file(p.path, o.copy.get(), [&] { return open_mcap(readable); });
  } else {
    o.source = open_db3(readable, p.path, p.name, o.copy != nullptr, count, p.notes);
  }
  return o;
}

enum class Blobs {
  kZstd,   // compression_mode MESSAGE: every data is one zstd frame
  kSniff,  // a data that begins with the zstd magic is one (a MESSAGE bag's file read alone; CDR
           // begins with a 0 byte, XCDR1 §10.2)
};

class Bag final : public MessageSource {
 public:
  /// `lone`: a single file given alone, which the errors name already (where() leaves it out).
  Bag(std::vector<Part> parts, Blobs blobs, bool lone, std::vector<std::string> notes)
      : parts_(std::move(parts)), blobs_(blobs), lone_(lone), notes_(std::move(notes)) {}

  /// The topics metadata.yaml lists, with the bag's counts, and those of the first file, which
  /// gives their definitions and stays open for read(). A later file's topic that metadata.yaml
  /// omits is noted when read.
  void list_topics(const std::vector<Rosbag2TopicInfo>& listed, const fs::path& metadata_yaml) {
    listing_ = Listing::kTopics;
    for (const Rosbag2TopicInfo& info : listed) {
      const std::size_t k = merge(Topic{info.name, info.type, info.serialization_format, "", "", 0},
                                  metadata_yaml.filename().string(), metadata_yaml);
      topics_[k].message_count = info.message_count;
    }
    open(0, false);
    listing_ = Listing::kDone;
  }

  /// The topics of every file, each opened in turn (their counts from the files); the last stays
  /// open.
  void list_topics_of_files() {
    listing_ = Listing::kTopicsAndCounts;
    for (std::uint32_t file = 0; file < parts_.size(); ++file) open(file, true);
    listing_ = Listing::kDone;
  }

  const std::vector<Topic>& topics() const override { return topics_; }

  void read(const std::vector<std::size_t>& wanted, const std::function<void(const Message&)>& visit) override {
    std::vector<bool> want(topics_.size(), false);
    for (const std::size_t k : wanted)
      if (k < want.size()) want[k] = true;
    if (std::find(want.begin(), want.end(), true) == want.end()) return;
    for (std::uint32_t file = 0; file < parts_.size(); ++file) {
      throw_if_cancelled();
      OpenPart& o = open(file, false);
      std::vector<std::size_t> local;
      for (std::size_t i = 0; i < o.bag_topic.size(); ++i)
        if (o.bag_topic[i] != kNoTopic && want[o.bag_topic[i]]) local.push_back(i);
      const Part& p = parts_[file];
      if (!local.empty()) {
        naming_listed_file(p.path, o.copy.get(), [&] {
          o.source->read(local, [&](const Message& m) {
            Message out = m;
            out.topic = o.bag_topic[m.topic];
            out.file = file;
            out.data = blob(p, *o.source, m);
            visit(out);
          });
        });
      }
      close();
    }
  }

  std::string where(const Message& m) const override {
    if (m.file >= parts_.size()) return "message of no file of the bag";
    const Part& p = parts_[m.file];
    std::string at;
    if (open_ && open_->file == m.file) {
      Message inner = m;
      inner.file = 0;
      const auto local = std::find(open_->bag_topic.begin(), open_->bag_topic.end(), m.topic);
      inner.topic = static_cast<std::size_t>(local - open_->bag_topic.begin());
      at = open_->source->where(inner);
    } else {  // a message of a file read and closed since
      at = (p.storage == "mcap" ? "record at byte " : "messages row ") + std::to_string(m.position);
    }
    return lone_ ? at : p.name + ": " + at;
  }

  std::vector<std::string> notes() const override {
    std::vector<std::string> all = notes_;
    for (const Part& p : parts_) all.insert(all.end(), p.notes.begin(), p.notes.end());
    if (open_)
      for (const std::string& n : open_->source->notes()) all.push_back(parts_[open_->file].name + ": " + n);
    return all;
  }

 private:
  OpenPart& open(std::uint32_t file, bool count) {
    if (open_ && open_->file == file) return *open_;
    close();
    Part& p = parts_[file];
    open_ = open_part(file, p, count);
    for (const Topic& t : open_->source->topics()) open_->bag_topic.push_back(merge(t, p.name, p.path));
    return *open_;
  }

  void close() {
    if (!open_) return;
    Part& p = parts_[open_->file];
    for (const std::string& n : open_->source->notes()) p.notes.push_back(p.name + ": " + n);
    open_.reset();  // the source, then its copy
  }

  // A topic not met before is the bag's while listing, else one metadata.yaml omits (not read).
  std::size_t merge(const Topic& t, const std::string& name, const fs::path& path) {
    const auto at = index_of_name_.find(t.name);
    if (at == index_of_name_.end() && listing_ == Listing::kDone) {
      parts_[open_->file].notes.push_back(name + ": topic '" + t.name + "' (" + t.type +
                                          ") is not among metadata.yaml's topics: not read");
      return kNoTopic;
    }
    if (at == index_of_name_.end()) {
      index_of_name_.emplace(t.name, topics_.size());
      topics_.push_back(t);
      first_named_in_.push_back(name);
      return topics_.size() - 1;
    }
    const std::size_t k = at->second;
    Topic& same = topics_[k];
    if (same.type != t.type)
      refuse(path, "topic '" + t.name + "' is " + t.type + " here but " + same.type + " in " + first_named_in_[k]);
    if (same.schema.empty()) {
      same.schema = t.schema;
      same.schema_encoding = t.schema_encoding;
    }
    if (listing_ == Listing::kTopicsAndCounts) same.message_count += t.message_count;
    return k;
  }

  std::string_view blob(const Part& p, const MessageSource& source, const Message& m) {
    if (blobs_ == Blobs::kSniff && !starts_with(m.data, kZstdMagic)) return m.data;
    if (blobs_ == Blobs::kSniff && !sniffed_) {
      sniffed_ = true;
      notes_.push_back(p.name + ": messages stored as zstd frames (a MESSAGE-compressed bag's file): decompressed");
    }
    decompress(Compression::kZstd, m.data, std::nullopt, kMaxMessageBytes, buffer_, p.path, source.where(m));
    return buffer_;
  }

  std::vector<Part> parts_;
  Blobs blobs_;
  bool lone_;
  std::vector<std::string> notes_;
  std::optional<OpenPart> open_;  // the one file open
  enum class Listing { kTopics, kTopicsAndCounts, kDone } listing_ = Listing::kTopics;
  std::vector<Topic> topics_;
  std::unordered_map<std::string, std::size_t> index_of_name_;
  std::vector<std::string> first_named_in_;  // per topic: the file (or metadata.yaml) that named it first
  std::string buffer_;                       // a decompressed message
  bool sniffed_ = false;
};

// ---------------------------------------------------------------------------------------------
// Opening.

std::string bag_files_hint(const fs::path& folder) {
  std::string files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string ext = it->path().extension().string();
    if (ext == ".db3" || ext == ".mcap") files += (files.empty() ? "" : ", ") + it->path().filename().string();
  }
  return files.empty() ? "" : " (it holds " + files + ": give one of them to read it alone)";
}

std::unique_ptr<MessageSource> open_folder(const fs::path& folder, const fs::path& metadata_yaml) {
  const Rosbag2Metadata meta = read_rosbag2_metadata(metadata_yaml);
  std::vector<Part> parts;
  for (Rosbag2File& f : rosbag2_files(meta, folder, metadata_yaml))
    parts.push_back({std::move(f.listed), std::move(f.path), meta.storage_identifier, {}});
  auto bag = std::make_unique<Bag>(std::move(parts),
                                   meta.compression == Rosbag2Compression::kMessage ? Blobs::kZstd : Blobs::kSniff,
                                   false, meta.notes);
  if (meta.topics.empty()) {
    bag->list_topics_of_files();
  } else {
    bag->list_topics(meta.topics, metadata_yaml);
  }
  return bag;
}

}  // namespace

std::unique_ptr<MessageSource> open_rosbag2(const std::filesystem::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const fs::path yaml = path / "metadata.yaml";
    if (!fs::exists(yaml, ec))
      refuse(path, "a folder without metadata.yaml is not a rosbag2 bag" + bag_files_hint(path));
    return open_folder(path, yaml);
  }
  if (!fs::exists(path, ec)) refuse(path, "no such file or folder");
  if (!fs::is_regular_file(path, ec)) refuse(path, "not a regular file (a FIFO or a device?)");
  if (path.extension() == ".yaml") return open_folder(path.parent_path(), path);  // the bag's metadata.yaml
  const std::string head = head_of(path, kSqliteMagic.size());
  if (starts_with(head, kMcapMagic)) return open_mcap(path);
  if (!starts_with(head, kSqliteMagic) && !starts_with(head, kZstdMagic))
    refuse(path, "not a rosbag2 file: neither a SQLite database (a .db3) nor an MCAP file, and no metadata.yaml");
  std::vector<Part> parts{{path.filename().string(), path, "", {}}};
  auto bag = std::make_unique<Bag>(std::move(parts), Blobs::kSniff, true, std::vector<std::string>{});
  bag->list_topics_of_files();
  return bag;
}

}  // namespace inswb::detail::ros2
