// One file of rosbag2's sqlite3 storage (a .db3), read as rosbag2_storage_sqlite3's SqliteStorage
// writes it (sqlite_storage.cpp, initialize()): every layout has topics(id, name, type,
// serialization_format, ...) and messages(id, topic_id, timestamp, data); Humble adds the schema
// and metadata tables (schema_version 3), Iron and Jazzy message_definitions(topic_type, encoding,
// encoded_message_definition, ...) and topics.type_description_hash (schema_version 4). Columns
// are looked up by name, as SqliteStorage does, so the layouts need no version switch. Opened
// through libsqlite3 (sqlite.org/c3ref) with a file: URI (sqlite.org/uri.html).
#include "rosbag2_sqlite.hpp"

#include <sqlite3.h>

#include <array>
#include <cctype>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <optional>
#include <set>
#include <unordered_map>
#include <utility>

namespace inswb::detail::ros2 {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const fs::path& file, const std::string& why) { throw InputError(file.string(), 0, 0, why); }

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

enum class SqliteOpen {
  kImmutable,  // sqlite.org/uri.html: no lock, no journal, nothing written: read-only folders work
  kReadOnly,   // a write-ahead log to read beside the file, or our own temporary copy
};

// sqlite.org/uri.html §3.1: the path part of a file: URI, every byte but unreserved ones escaped.
std::string file_uri(const fs::path& path, SqliteOpen how) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  std::string uri = "file:";
  for (const unsigned char c : (ec ? path : absolute).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      uri += {'%', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return uri + (how == SqliteOpen::kImmutable ? "?immutable=1" : "?mode=ro");
}

std::string column_text(sqlite3_stmt* s, int column) {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, column));
  return text ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(s, column))) : std::string();
}

class SqliteFile final : public MessageSource {
 public:
  /// `error_file`: the InputErrors' file (the listed file, also for a decompressed copy at `path`).
  SqliteFile(const fs::path& path, fs::path error_file, SqliteOpen how, bool count_messages)
      : error_file_(std::move(error_file)) {
    open(path, how);
    check_layout();
    load_topics();
    load_definitions();
    if (count_messages) load_counts();
  }

  const std::vector<Topic>& topics() const override { return topics_; }
  std::vector<std::string> notes() const override { return notes_; }
  // A folder's bag puts the file's name in front (a lone file's errors name it already).
  std::string where(const Message& m) const override { return "messages row " + std::to_string(m.position); }

  void read(const std::vector<std::size_t>& wanted, const std::function<void(const Message&)>& visit) override {
    const std::set<std::size_t> want(wanted.begin(), wanted.end());
    std::string ids;
    for (const auto& [id, index] : index_of_id_)
      if (want.count(index)) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    // Rows whose topic_id names no topic are selected too, to be refused rather than skipped.
    const Stmt s = prepare("SELECT topic_id, timestamp, data, id FROM messages WHERE topic_id IN (" + ids +
                           ") OR topic_id NOT IN (SELECT id FROM topics) OR typeof(topic_id) <> 'integer' "
                           "ORDER BY timestamp, id");
    std::optional<std::uint64_t> last_row;
    for (std::uint64_t k = 0;; ++k) {
      if ((k & 0xFFFF) == 0) throw_if_cancelled();  // Ctrl-C in a long recording
      const int rc = sqlite3_step(s.get());
      if (rc == SQLITE_DONE) break;
      if (rc != SQLITE_ROW) fail(last_row ? "messages (after row " + std::to_string(*last_row) + "): " : "messages: ");
      const Message m = message_of(s.get());
      visit(m);
      last_row = m.position;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    if (!db_) refuse(error_file_, what + "SQLite: out of memory");
    const std::string why = std::string("SQLite: ") + sqlite3_errmsg(db_.get());
    if (sqlite3_errcode(db_.get()) == SQLITE_TOOBIG)
      refuse(error_file_, what + "a value longer than the 64 MiB a message may take (" + why + ")");
    refuse(error_file_, what + why);
  }
  [[noreturn]] void not_a_bag(const std::string& why) const {
    refuse(error_file_, "a SQLite database that is not a rosbag2 bag: " + why);
  }

  void open(const fs::path& path, SqliteOpen how) {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(file_uri(path, how).c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
    db_.reset(db);
    if (rc != SQLITE_OK) fail("cannot open: ");
    // No row this reader takes is longer: SQLite refuses a longer value (SQLITE_TOOBIG) before
    // allocating it.
    sqlite3_limit(db_.get(), SQLITE_LIMIT_LENGTH, static_cast<int>(kMaxMessageBytes));
    sqlite3_busy_timeout(db_.get(), 2000);
  }

  Stmt prepare(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &s, nullptr) != SQLITE_OK) fail("");
    return Stmt(s);
  }

  std::set<std::string> names(const std::string& sql) const {
    std::set<std::string> out;
    const Stmt s = prepare(sql);
    for (int rc; (rc = sqlite3_step(s.get())) != SQLITE_DONE;) {
      if (rc != SQLITE_ROW) fail("");
      out.insert(column_text(s.get(), 0));
    }
    return out;
  }

  std::set<std::string> columns_of(const char* table) const {
    return names(std::string("SELECT name FROM pragma_table_info('") + table + "')");
  }

  void check_layout() {
    tables_ = names("SELECT name FROM sqlite_master WHERE type = 'table'");
    const std::pair<const char*, std::array<const char*, 4>> needed[] = {
        {"topics", {"id", "name", "type", "serialization_format"}},
        {"messages", {"id", "topic_id", "timestamp", "data"}}};
    for (const auto& [table, columns] : needed) {
      if (!tables_.count(table)) not_a_bag(std::string("no '") + table + "' table");
      const std::set<std::string> have = columns_of(table);
      for (const char* c : columns)
        if (!have.count(c)) not_a_bag(std::string("table '") + table + "' has no column '" + c + "'");
    }
  }

  void load_topics() {
    const Stmt s = prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    for (int rc; (rc = sqlite3_step(s.get())) != SQLITE_DONE;) {
      if (rc != SQLITE_ROW) fail("topics: ");
      const std::int64_t id = sqlite3_column_int64(s.get(), 0);
      const std::string row = "topics row " + std::to_string(id) + ": ";
      if (sqlite3_column_type(s.get(), 0) != SQLITE_INTEGER)
        refuse(error_file_, "topics: a row whose id is no integer");
      Topic t{column_text(s.get(), 1), column_text(s.get(), 2), column_text(s.get(), 3), "", "", 0};
      if (t.name.empty()) refuse(error_file_, row + "the topic has no name");
      if (t.type.empty()) refuse(error_file_, row + "topic '" + t.name + "' has no type");
      const auto [same, is_new] = index_of_name_.emplace(t.name, topics_.size());
      if (!is_new && topics_[same->second].type != t.type)
        refuse(error_file_, row + "topic '" + t.name + "' is " + t.type + " here and " + topics_[same->second].type +
                                " in an earlier row");
      index_of_id_[id] = same->second;
      if (is_new) topics_.push_back(std::move(t));
    }
  }

  // Iron and later: the definition rosbag2 found for each type (encoding "unknown" and no text
  // when it found none).
  void load_definitions() {
    if (!tables_.count("message_definitions")) return;
    const std::set<std::string> have = columns_of("message_definitions");
    for (const char* c : {"topic_type", "encoding", "encoded_message_definition"}) {
      if (have.count(c)) continue;
      notes_.push_back(std::string("table message_definitions has no column '") + c +
                       "': the topics' definitions were not read");
      return;
    }
    // By type: a crafted file of 10^5 topics and 10^5 definitions took 53 s matched pairwise.
    std::unordered_map<std::string, std::vector<std::size_t>> topics_of_type;
    for (std::size_t k = 0; k < topics_.size(); ++k) topics_of_type[topics_[k].type].push_back(k);
    const Stmt s =
        prepare("SELECT topic_type, encoding, encoded_message_definition FROM message_definitions ORDER BY id");
    for (int rc; (rc = sqlite3_step(s.get())) != SQLITE_DONE;) {
      if (rc != SQLITE_ROW) fail("message_definitions: ");
      const auto of_type = topics_of_type.find(column_text(s.get(), 0));
      const std::string encoding = column_text(s.get(), 1);
      if (of_type == topics_of_type.end() || encoding.empty() || encoding == "unknown") continue;
      const std::string text = column_text(s.get(), 2);
      if (text.empty()) continue;
      for (const std::size_t k : of_type->second) {
        if (!topics_[k].schema.empty()) continue;  // the first definition of the type
        topics_[k].schema_encoding = encoding;
        topics_[k].schema = text;
      }
    }
  }

  void load_counts() {
    const Stmt s = prepare("SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    for (int rc; (rc = sqlite3_step(s.get())) != SQLITE_DONE;) {
      if (rc != SQLITE_ROW) fail("messages: ");
      const auto it = index_of_id_.find(sqlite3_column_int64(s.get(), 0));
      if (it != index_of_id_.end() && sqlite3_column_type(s.get(), 0) == SQLITE_INTEGER)
        topics_[it->second].message_count += static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 1));
    }
  }

  Message message_of(sqlite3_stmt* s) const {
    Message m;
    if (sqlite3_column_type(s, 3) != SQLITE_INTEGER) refuse(error_file_, "messages: a row whose id is no integer");
    m.position = static_cast<std::uint64_t>(sqlite3_column_int64(s, 3));
    const auto bad = [&](const std::string& why) {
      refuse(error_file_, "messages row " + std::to_string(m.position) + ": " + why);
    };
    if (sqlite3_column_type(s, 0) != SQLITE_INTEGER) bad("topic_id is no integer");
    const std::int64_t topic_id = sqlite3_column_int64(s, 0);
    const auto it = index_of_id_.find(topic_id);
    if (it == index_of_id_.end()) bad("topic_id " + std::to_string(topic_id) + " is in no row of the topics table");
    m.topic = it->second;
    if (sqlite3_column_type(s, 1) != SQLITE_INTEGER) bad("timestamp is no integer");
    m.log_time_ns = sqlite3_column_int64(s, 1);
    if (sqlite3_column_type(s, 2) != SQLITE_BLOB) bad("data is no BLOB");
    const void* data = sqlite3_column_blob(s, 2);
    m.data = std::string_view(static_cast<const char*>(data), static_cast<std::size_t>(sqlite3_column_bytes(s, 2)));
    return m;
  }

  fs::path error_file_;
  std::unique_ptr<sqlite3, DbClose> db_;
  std::set<std::string> tables_;
  std::vector<Topic> topics_;
  std::unordered_map<std::int64_t, std::size_t> index_of_id_;   // topics.id -> index in topics_
  std::unordered_map<std::string, std::size_t> index_of_name_;  // a name in several rows is one topic
  std::vector<std::string> notes_;
};

}  // namespace

std::unique_ptr<MessageSource> open_db3(const fs::path& path, const fs::path& listed, const std::string& name,
                                        bool decompressed_copy, bool count_messages, std::vector<std::string>& notes) {
  if (decompressed_copy) return std::make_unique<SqliteFile>(path, listed, SqliteOpen::kReadOnly, count_messages);
  // A recording that did not close (rosbag2's resilient preset writes in WAL mode) leaves its last
  // pages in the -wal file, which an immutable open would ignore.
  // Reading it takes SQLite's shared-memory index (-shm) beside the file (sqlite.org/wal.html,
  // "Read-Only Databases"): a read-only open may create it, which is said rather than avoided, as
  // avoiding it would take a temporary copy of the whole recording. An empty or absent -wal is read immutably: nothing
  // written beside the bag.
  std::error_code ec;
  const fs::path wal = path.string() + "-wal", shm = path.string() + "-shm";
  const std::uintmax_t wal_bytes = fs::exists(wal, ec) ? fs::file_size(wal, ec) : 0;
  if (wal_bytes > 0 && !ec) {
    const std::string unclosed = name + ": the recording was not closed (or is still running): its write-ahead log " +
                                 wal.filename().string() + " (" + std::to_string(wal_bytes) + " bytes) ";
    const bool had_shm = fs::exists(shm, ec);
    try {
      auto db = std::make_unique<SqliteFile>(path, listed, SqliteOpen::kReadOnly, count_messages);
      notes.push_back(unclosed + "was read with it" +
                      (!had_shm && fs::exists(shm, ec)
                           ? "; SQLite created " + shm.filename().string() + " beside it (its index of the log)"
                           : ""));
      return db;
    } catch (const InputError& e) {
      notes.push_back(unclosed + "was not read (" + e.reason() + "): its last messages are missing");
    }
  }
  return std::make_unique<SqliteFile>(path, listed, SqliteOpen::kImmutable, count_messages);
}

}  // namespace inswb::detail::ros2
