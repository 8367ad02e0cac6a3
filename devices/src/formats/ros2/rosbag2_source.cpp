// rosbag2 bags without ROS: a bag folder (metadata.yaml and the files it lists, sqlite3 or mcap
// storage, zstd file or message compression) or a lone .db3, as one MessageSource. The files are
// read in metadata.yaml's order (rosbag2_metadata.cpp) and their topics merged by name;
// compression is rosbag2_compression's zstd (RFC 8878): a FILE bag's files streamed to a temporary
// copy, a MESSAGE bag's data decompressed message by message. One .db3 is rosbag2_sqlite.cpp's,
// an mcap-storage file mcap_source.cpp's.
#include <zstd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <inswb/devices/error.hpp>
#include <optional>
#include <unordered_map>
#include <utility>

#include "decompress.hpp"
#include "message_source.hpp"
#include "rosbag2_metadata.hpp"
#include "rosbag2_sqlite.hpp"

namespace inswb::detail::ros2 {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMaxFileBytes = 64ull << 30;               // a FILE-compressed bag file, decompressed
constexpr std::string_view kSqliteMagic("SQLite format 3\0", 16);  // sqlite.org/fileformat.html §1.3.1
constexpr std::string_view kMcapMagic("\x89MCAP0\r\n", 8);         // mcap.dev/spec §Magic
constexpr std::string_view kZstdMagic("\x28\xB5\x2F\xFD", 4);      // RFC 8878 §3.1.1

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
// A decompressed copy of a FILE-compressed bag file, removed with the source (also when opening
// fails half way, as the source's parts are unwound).

class TempFile {
 public:
  explicit TempFile(const std::string& name) {
    static std::atomic<unsigned> counter{0};
    std::error_code ec;
    const fs::path dir = fs::temp_directory_path(ec);
    if (ec) refuse(name, "no folder for a temporary file: " + ec.message());
    // The clock and the counter make the name unlikely to exist; "x" makes an existing one harmless.
    for (int attempt = 0; attempt < 100 && !stream_; ++attempt) {
      const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
      path_ = dir / ("inswb-rosbag2-" + std::to_string(now) + "-" + std::to_string(counter++) + "-" + name);
      stream_ = std::fopen(path_.c_str(), "wbx");  // C11 "x": created here, never an existing file
    }
    if (!stream_) refuse(path_, std::string("cannot create a temporary file: ") + std::strerror(errno));
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (stream_) std::fclose(stream_);
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path_.string() + suffix, ec);
  }
  const fs::path& path() const { return path_; }
  std::FILE* stream() const { return stream_; }
  void close(const fs::path& source) {
    const bool ok = std::fclose(stream_) == 0;
    stream_ = nullptr;
    if (!ok) refuse(source, "cannot write its decompressed copy " + path_.string() + ": " + std::strerror(errno));
  }

 private:
  fs::path path_;
  std::FILE* stream_ = nullptr;
};

// Streams `in` (zstd frames, RFC 8878) into `out` window by window, so that a bag file of many
// GiB takes two buffers of memory. decompress() holds its whole output in memory, which suits a
// message, not a file.
void unzstd_file(const fs::path& in, TempFile& out) {
  std::ifstream src(in, std::ios::binary);
  if (!src) refuse(in, "cannot open the file");
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  if (!dctx) refuse(in, "zstd: out of memory");
  std::vector<char> src_buf(ZSTD_DStreamInSize()), dst_buf(ZSTD_DStreamOutSize());
  std::uint64_t total_bytes = 0, read_bytes = 0;
  std::size_t hint = 1;  // 0 once a frame is whole and flushed
  while (src.read(src_buf.data(), static_cast<std::streamsize>(src_buf.size())) || src.gcount() > 0) {
    ZSTD_inBuffer input{src_buf.data(), static_cast<std::size_t>(src.gcount()), 0};
    read_bytes += input.size;
    ZSTD_outBuffer output{dst_buf.data(), dst_buf.size(), 0};
    // A full output window may hide more output even when the input is used up (zstd's rule),
    // unless the frame just ended: called again, zstd would wait for another frame.
    do {
      output.pos = 0;
      hint = ZSTD_decompressStream(dctx.get(), &output, &input);
      if (ZSTD_isError(hint))
        refuse(in, "byte " + std::to_string(read_bytes - input.size + input.pos) + ": corrupt zstd data (" +
                       ZSTD_getErrorName(hint) + ")");
      total_bytes += output.pos;
      if (total_bytes > kMaxFileBytes) refuse(in, "decompresses to more than the 64 GiB a bag file may take");
      if (std::fwrite(dst_buf.data(), 1, output.pos, out.stream()) != output.pos)
        refuse(in, "cannot write its decompressed copy " + out.path().string() + ": " + std::strerror(errno));
    } while (input.pos < input.size || (output.pos == output.size && hint != 0));
  }
  if (read_bytes == 0) refuse(in, "an empty file, where a zstd-compressed bag file was expected");
  if (hint != 0) refuse(in, "the file ends inside a zstd frame (cut short?)");
  out.close(in);
}

// ---------------------------------------------------------------------------------------------
// The bag: its files in order, their topics merged by name.

struct Part {
  std::string name;                       // as listed: "bag_0.db3", "bag_0.db3.zstd"
  fs::path path;                          // the listed file
  std::unique_ptr<TempFile> copy;         // FILE compression: the decompressed file
  std::unique_ptr<MessageSource> source;  // after `copy`: closed before the copy is removed
  std::vector<std::size_t> bag_topic;     // the part's topic index -> the bag's
  bool is_copy(const InputError& e) const { return copy && e.file() == copy->path().string(); }
};

// An error of open_mcap about a decompressed copy names the listed file instead.
template <class F>
auto naming_listed_file(const Part& p, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!p.is_copy(e)) throw;
    throw InputError(p.path.string(), e.line(), e.column(), "decompressed: " + e.reason());
  }
}

enum class Blobs {
  kZstd,   // compression_mode MESSAGE: every data is one zstd frame
  kSniff,  // a data that begins with the zstd magic is one (a MESSAGE bag's file read alone; CDR
           // begins with a 0 byte, XCDR1 §10.2)
};

class Bag final : public MessageSource {
 public:
  explicit Bag(Blobs blobs, std::vector<std::string> notes) : blobs_(blobs), notes_(std::move(notes)) {}

  void add(Part part) {
    const std::vector<Topic>& topics = part.source->topics();
    for (const Topic& t : topics) part.bag_topic.push_back(merge(t, part.name, part.path));
    parts_.push_back(std::move(part));
  }

  /// metadata.yaml's counts are the bag's; a topic it lists that no file holds is a topic too.
  void take_counts(const Rosbag2Metadata& meta, const fs::path& metadata_yaml) {
    for (const Rosbag2TopicInfo& info : meta.topics) {
      const std::size_t k = merge(Topic{info.name, info.type, info.serialization_format, "", "", 0},
                                  metadata_yaml.filename().string(), metadata_yaml);
      topics_[k].message_count = info.message_count;
    }
  }

  void note(std::string n) { notes_.push_back(std::move(n)); }

  const std::vector<Topic>& topics() const override { return topics_; }

  void read(const std::vector<std::size_t>& wanted, const std::function<void(const Message&)>& visit) override {
    std::vector<bool> want(topics_.size(), false);
    for (const std::size_t k : wanted)
      if (k < want.size()) want[k] = true;
    for (std::uint32_t file = 0; file < parts_.size(); ++file) {
      Part& p = parts_[file];
      std::vector<std::size_t> local;
      for (std::size_t i = 0; i < p.bag_topic.size(); ++i)
        if (want[p.bag_topic[i]]) local.push_back(i);
      if (local.empty()) continue;
      naming_listed_file(p, [&] {
        p.source->read(local, [&](const Message& m) {
          Message out = m;
          out.topic = p.bag_topic[m.topic];
          out.file = file;
          out.data = blob(p, m);
          visit(out);
        });
      });
    }
  }

  std::string where(const Message& m) const override {
    if (m.file >= parts_.size()) return "message of no file of the bag";
    const Part& p = parts_[m.file];
    Message inner = m;
    inner.file = 0;
    const auto local = std::find(p.bag_topic.begin(), p.bag_topic.end(), m.topic);
    inner.topic = static_cast<std::size_t>(local - p.bag_topic.begin());
    return p.name + ": " + p.source->where(inner);
  }

  std::vector<std::string> notes() const override {
    std::vector<std::string> all = notes_;
    for (const Part& p : parts_)
      for (const std::string& n : p.source->notes()) all.push_back(p.name + ": " + n);
    return all;
  }

 private:
  std::size_t merge(const Topic& t, const std::string& name, const fs::path& path) {
    const auto [at, is_new] = index_of_name_.emplace(t.name, topics_.size());
    const std::size_t k = at->second;
    if (is_new) {
      topics_.push_back(t);
      first_named_in_.push_back(name);
      return k;
    }
    Topic& same = topics_[k];
    if (same.type != t.type)
      refuse(path, "topic '" + t.name + "' is " + t.type + " here but " + same.type + " in " + first_named_in_[k]);
    if (same.schema.empty()) {
      same.schema = t.schema;
      same.schema_encoding = t.schema_encoding;
    }
    same.message_count += t.message_count;
    return k;
  }

  std::string_view blob(const Part& p, const Message& m) {
    if (blobs_ == Blobs::kSniff && !starts_with(m.data, kZstdMagic)) return m.data;
    if (blobs_ == Blobs::kSniff && !sniffed_) {
      sniffed_ = true;
      notes_.push_back(p.name + ": messages stored as zstd frames (a MESSAGE-compressed bag's file): decompressed");
    }
    decompress(Compression::kZstd, m.data, std::nullopt, kMaxMessageBytes, buffer_, p.path, p.source->where(m));
    return buffer_;
  }

  Blobs blobs_;
  std::vector<std::string> notes_;
  std::vector<Part> parts_;
  std::vector<Topic> topics_;
  std::unordered_map<std::string, std::size_t> index_of_name_;
  std::vector<std::string> first_named_in_;  // per topic: the file (or metadata.yaml) that named it first
  std::string buffer_;                       // a decompressed message
  bool sniffed_ = false;
};

// ---------------------------------------------------------------------------------------------
// Opening.

// `storage`: "sqlite3", "mcap", or "" (a lone file: told by its first bytes).
Part open_part(std::string name, fs::path path, std::string storage, bool count, std::vector<std::string>& notes) {
  Part p{std::move(name), std::move(path), nullptr, nullptr, {}};
  fs::path readable = p.path;
  if (starts_with(head_of(p.path, kZstdMagic.size()), kZstdMagic)) {
    std::string plain = p.path.filename().string();
    if (plain.size() > 5 && plain.compare(plain.size() - 5, 5, ".zstd") == 0) plain.resize(plain.size() - 5);
    p.copy = std::make_unique<TempFile>(plain);
    unzstd_file(p.path, *p.copy);
    readable = p.copy->path();
  }
  if (storage.empty()) storage = starts_with(head_of(readable, kMcapMagic.size()), kMcapMagic) ? "mcap" : "sqlite3";
  if (storage == "mcap") {
    p.source = naming_listed_file(p, [&] { return open_mcap(readable); });
  } else {
    p.source = open_db3(readable, p.path, p.name, p.copy != nullptr, count, notes);
  }
  return p;
}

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
  auto bag = std::make_unique<Bag>(meta.compression == Rosbag2Compression::kMessage ? Blobs::kZstd : Blobs::kSniff,
                                   meta.notes);
  std::vector<std::string> notes;
  for (const std::string& listed : meta.relative_file_paths) {
    fs::path path = fs::path(listed).is_absolute() ? fs::path(listed) : folder / listed;
    std::error_code ec;
    // rosbag2 lists a FILE-compressed file by its compressed name; one listed by its plain name is
    // found too.
    if (!fs::exists(path, ec) && meta.compression == Rosbag2Compression::kFile &&
        fs::exists(path.string() + ".zstd", ec))
      path += ".zstd";
    if (!fs::is_regular_file(path, ec)) refuse(path, "listed in " + metadata_yaml.string() + " but missing");
    bag->add(open_part(listed, path, meta.storage_identifier, false, notes));
  }
  bag->take_counts(meta, metadata_yaml);
  for (std::string& n : notes) bag->note(std::move(n));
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
  if (!fs::is_regular_file(path, ec)) refuse(path, "no such file or folder");
  if (path.extension() == ".yaml") return open_folder(path.parent_path(), path);  // the bag's metadata.yaml
  const std::string head = head_of(path, kSqliteMagic.size());
  if (starts_with(head, kMcapMagic)) return open_mcap(path);
  if (!starts_with(head, kSqliteMagic) && !starts_with(head, kZstdMagic))
    refuse(path, "not a rosbag2 file: neither a SQLite database (a .db3) nor an MCAP file, and no metadata.yaml");
  std::vector<std::string> notes;
  Part p = open_part(path.filename().string(), path, "", true, notes);
  auto bag = std::make_unique<Bag>(Blobs::kSniff, std::move(notes));
  bag->add(std::move(p));
  return bag;
}

}  // namespace inswb::detail::ros2
