// rosbag2 bags written by an independent writer (tests/support/csv_to_rosbag2.py: Python's sqlite3,
// CDR packed by hand, the zstd tool) from a CSV of simulated samples, read through open_rosbag2:
// the topics, their types and counts, the messages' bytes and times, in every layout, split and
// compressed; broken bags are refused with a message that names the file and the fault.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <cstdlib>
#include <cstring>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <optional>

#include "formats/ros2/message_source.hpp"
#include "shared_data.hpp"

namespace inswb {
namespace {

namespace fs = std::filesystem;
using detail::ros2::Message;
using detail::ros2::MessageSource;
using detail::ros2::open_rosbag2;
using detail::ros2::Topic;
using ::testing::HasSubstr;

constexpr std::int64_t kT0Ns = 1'700'000'000'000'000'000LL;  // the writer's default --t0
constexpr std::int64_t kRecordLagNs = 1'000'000;             // record time = stamp + 1 ms
constexpr std::size_t kImuBytes = 324;                       // encapsulation + Imu with frame "imu_link"

struct Row {
  std::size_t topic;
  std::int64_t t_ns;
  std::string data;
  std::uint32_t file;
  std::uint64_t position;
  std::string where;
};

std::vector<Row> read_all(MessageSource& s, const std::vector<std::size_t>& wanted) {
  std::vector<Row> rows;
  s.read(wanted, [&](const Message& m) {
    rows.push_back({m.topic, m.log_time_ns, std::string(m.data), m.file, m.position, s.where(m)});
  });
  return rows;
}

std::size_t topic_index(const MessageSource& s, const std::string& name) {
  const auto& t = s.topics();
  const auto it = std::find_if(t.begin(), t.end(), [&](const Topic& x) { return x.name == name; });
  EXPECT_NE(it, t.end()) << name;
  return static_cast<std::size_t>(it - t.begin());
}

std::string error_of(const fs::path& p) {
  try {
    auto s = open_rosbag2(p);
    std::vector<std::size_t> all(s->topics().size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    s->read(all, [](const Message&) {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

int run(const std::string& cmd) { return std::system(cmd.c_str()); }

std::size_t temp_copies(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind("inswb-rosbag2-", 0) == 0;
  return n;
}

// `text` with `from` replaced by `to` (once, where it must be).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// TMPDIR (the decompressed copies' folder) set for a scope.
class ScopedTmpdir {
 public:
  explicit ScopedTmpdir(const fs::path& dir) {
    if (const char* old = std::getenv("TMPDIR")) saved_ = old;
    setenv("TMPDIR", dir.c_str(), 1);
  }
  ~ScopedTmpdir() { saved_ ? setenv("TMPDIR", saved_->c_str(), 1) : unsetenv("TMPDIR"); }

 private:
  std::optional<std::string> saved_;
};

class Rosbag2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testsupport::temp_dir("rosbag2");
    SimulationConfig c;
    c.rate_hz = 200.0;
    c.site = {units::deg_to_rad(47.4), 0.0, 0.0};
    c.motion.C_b_n0 = Eigen::Matrix3d::Identity();
    c.motion.segments.push_back({MotionSegment::Kind::kHold, 2.0});
    c.gyro_noise.white = 1e-4;
    c.accel_noise.white = 1e-3;
    log_ = simulate(c).log;
    write_imu_log(log_, dir_ / "imu.csv", LogFormat::kCsv);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir_, ec)) fs::permissions(e.path(), fs::perms::all, ec);
    fs::remove_all(dir_, ec);
  }
  /// The bag `name` (a folder with --folder, else a .db3) written from the CSV.
  static fs::path to_bag(const std::string& name, const std::string& args, const std::string& csv = "imu.csv") {
    const fs::path out = dir_ / name;
    const int rc = run("/usr/bin/python3 " + (testsupport::source_dir() / "tests/support/csv_to_rosbag2.py").string() +
                       " " + (dir_ / csv).string() + " " + out.string() + " " + args);
    EXPECT_EQ(rc, 0) << name << " " << args;
    return out;
  }
  /// Runs Python `code` with sys.argv[1] = `arg` (a broken bag made by hand).
  static void python(const std::string& code, const fs::path& arg) {
    testsupport::write_text(dir_ / "edit.py", "import sqlite3, sys\n" + code);
    ASSERT_EQ(run("/usr/bin/python3 " + (dir_ / "edit.py").string() + " " + arg.string()), 0) << code;
  }
  static std::size_t n() { return log_.size(); }
  static fs::path dir_;
  static ImuLog log_;
};
fs::path Rosbag2::dir_;
ImuLog Rosbag2::log_;

TEST_F(Rosbag2, EveryLayoutGivesTheTopicsTimesAndBytes) {
  for (const char* layout : {"foxy", "humble", "iron"}) {
    const fs::path db3 = to_bag(std::string(layout) + ".db3", std::string("--layout ") + layout);
    const auto s = open_rosbag2(db3);
    ASSERT_EQ(s->topics().size(), 1u) << layout;
    const Topic& t = s->topics()[0];
    EXPECT_EQ(t.name, "/imu");
    EXPECT_EQ(t.type, "sensor_msgs/msg/Imu");
    EXPECT_EQ(t.encoding, "cdr");
    EXPECT_EQ(t.message_count, n()) << layout;  // COUNT(*): a lone .db3 has no metadata.yaml
    if (std::string(layout) == "iron") {
      EXPECT_EQ(t.schema_encoding, "ros2msg");
      EXPECT_EQ(t.schema.rfind("# This is a message to hold data from an IMU", 0), 0u);
      EXPECT_THAT(t.schema, HasSubstr("\n" + std::string(80, '=') + "\nMSG: std_msgs/Header\n"));
    } else {
      EXPECT_EQ(t.schema, "") << layout;  // no message_definitions before Iron
      EXPECT_EQ(t.schema_encoding, "");
    }
    const std::vector<Row> rows = read_all(*s, {0});
    ASSERT_EQ(rows.size(), n()) << layout;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      EXPECT_EQ(rows[k].t_ns, kT0Ns + log_.t_ns[k] + kRecordLagNs) << layout << " " << k;
      ASSERT_EQ(rows[k].data.size(), kImuBytes);
      EXPECT_EQ(rows[k].data.substr(0, 4), std::string("\0\1\0\0", 4));  // CDR little endian
      // header.stamp.sec, as the writer packed it (little endian int32 after the encapsulation)
      std::int32_t sec = 0;
      std::memcpy(&sec, rows[k].data.data() + 4, 4);
      EXPECT_EQ(sec, (kT0Ns + log_.t_ns[k]) / 1'000'000'000);
      EXPECT_EQ(rows[k].file, 0u);
      EXPECT_EQ(rows[k].position, k + 1);  // messages.id
    }
    EXPECT_EQ(rows[16].where, "messages row 17");  // a lone file: the error names it already
    EXPECT_TRUE(s->notes().empty());
  }
}

TEST_F(Rosbag2, FolderSplitAndCompressedBagsHoldTheSameMessages) {
  const auto s = open_rosbag2(to_bag("plain.db3", "--layout humble"));
  const std::vector<Row> want = read_all(*s, {0});
  struct Case {
    const char* name;
    const char* args;
    std::size_t files;
  };
  for (const Case& c : {Case{"folder", "--folder", 1}, Case{"split", "--folder --split 150", 3},
                        Case{"zfile", "--folder --split 150 --compression-mode file", 3},
                        Case{"zmsg", "--folder --compression-mode message", 1},
                        Case{"zmsg_iron", "--folder --layout iron --split 250 --compression-mode message", 2}}) {
    const fs::path bag = to_bag(c.name, std::string("--layout humble ") + c.args);
    const auto b = open_rosbag2(bag);
    ASSERT_EQ(b->topics().size(), 1u) << c.name;
    EXPECT_EQ(b->topics()[0].message_count, n()) << c.name;  // metadata.yaml's count
    const std::vector<Row> got = read_all(*b, {0});
    ASSERT_EQ(got.size(), want.size()) << c.name;
    std::vector<std::size_t> per_file(c.files, 0);
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].t_ns, want[k].t_ns) << c.name << " " << k;
      EXPECT_EQ(got[k].data, want[k].data) << c.name << " " << k;  // the same payload bytes
      ASSERT_LT(got[k].file, c.files);
      if (k > 0) {
        EXPECT_GE(got[k].file, got[k - 1].file);  // file by file
      }
      EXPECT_EQ(got[k].position, ++per_file[got[k].file]);  // each file's rows count from 1
    }
    if (c.files == 3) {
      EXPECT_EQ(per_file, (std::vector<std::size_t>{150, 150, n() - 300})) << c.name;
      const std::string third = std::string(c.name) + "_2.db3" + (std::string(c.name) == "zfile" ? ".zstd" : "");
      EXPECT_EQ(got[300].where, third + ": messages row 1");
    }
    EXPECT_TRUE(b->notes().empty()) << c.name;
  }
  // The folder's metadata.yaml names the bag as well as its folder.
  EXPECT_EQ(read_all(*open_rosbag2(dir_ / "split" / "metadata.yaml"), {0}).size(), n());
}

// Iron's default storage: the bag's files are MCAP files (Foxglove's writer: the fixtures of
// tests/fixtures/ros2), read through open_mcap, file by file.
TEST_F(Rosbag2, McapStorageFoldersReadFileByFile) {
  const fs::path fixtures = testsupport::source_dir() / "tests/fixtures/ros2";
  for (const bool compressed : {false, true}) {
    const fs::path bag = dir_ / (compressed ? "zmcap" : "mcap");
    fs::create_directories(bag);
    const std::string ext = compressed ? ".mcap.zstd" : ".mcap";
    for (const char* f : {"static_zstd", "static_lz4"}) {
      const fs::path to = bag / (std::string(f) + ".mcap");
      fs::copy_file(fixtures / (std::string(f) + ".mcap"), to, fs::copy_options::overwrite_existing);
      if (compressed) {
        ASSERT_EQ(run("zstd -q --rm -f -o " + to.string() + ".zstd " + to.string()), 0);
      }
    }
    testsupport::write_text(
        bag / "metadata.yaml",
        "rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n"
        "  topics_with_message_count:\n    - topic_metadata:\n        name: /imu\n"
        "        type: sensor_msgs/msg/Imu\n        serialization_format: cdr\n"
        "      message_count: 1200\n  compression_format: " +
            std::string(compressed ? "zstd" : "\"\"") + "\n  compression_mode: " + (compressed ? "FILE" : "\"\"") +
            "\n  relative_file_paths:\n    - static_zstd" + ext + "\n    - static_lz4" + ext + "\n");
    const auto s = open_rosbag2(bag);
    ASSERT_EQ(s->topics().size(), 1u);
    EXPECT_EQ(s->topics()[0].message_count, 1200u);
    EXPECT_EQ(s->topics()[0].schema_encoding, "ros2msg");
    const std::vector<Row> rows = read_all(*s, {0});
    ASSERT_EQ(rows.size(), 1200u);
    EXPECT_EQ(rows[599].file, 0u);
    EXPECT_EQ(rows[600].file, 1u);
    EXPECT_EQ(rows[0].data, rows[600].data);  // the same samples in both files
    EXPECT_EQ(rows[600].where.rfind("static_lz4" + ext + ": chunk at byte ", 0), 0u) << rows[600].where;
  }
  // A lone MCAP file is the MCAP storage itself.
  EXPECT_EQ(read_all(*open_rosbag2(fixtures / "static_none.mcap"), {0}).size(), 600u);
}

TEST_F(Rosbag2, TopicsOfSeveralTypesAreListedAndReadAlone) {
  const fs::path bag = to_bag("many",
                              "--folder --layout iron --split 300 --extra-imu-topic /imu2 --temp-topic /temp "
                              "--extra-topic /status:std_msgs/msg/String");
  const auto s = open_rosbag2(bag);
  ASSERT_EQ(s->topics().size(), 4u);
  const std::size_t imu = topic_index(*s, "/imu"), imu2 = topic_index(*s, "/imu2");
  const std::size_t temp = topic_index(*s, "/temp"), status = topic_index(*s, "/status");
  EXPECT_EQ(s->topics()[imu2].type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(s->topics()[temp].type, "sensor_msgs/msg/Temperature");
  EXPECT_EQ(s->topics()[status].type, "std_msgs/msg/String");
  EXPECT_EQ(s->topics()[status].schema,
            "# This was originally provided as an example message.\n"
            "# It is deprecated as of Foxy\n"
            "# It is recommended to create your own semantically meaningful message.\n"
            "# However if you would like to continue using this please use the "
            "equivalent in example_msgs.\n\nstring data\n");
  EXPECT_EQ(s->topics()[imu].message_count, n());
  EXPECT_EQ(s->topics()[status].message_count, 3u);
  const std::vector<Row> temps = read_all(*s, {temp});
  ASSERT_EQ(temps.size(), 2u);  // 1 Hz over the log of 0 to 1.995 s: at 0 and 1 s
  for (const Row& r : temps) {
    EXPECT_EQ(r.topic, temp);
    EXPECT_EQ(r.data.size(), 44u);  // encapsulation, header (frame "imu_link"), 2 float64
  }
  EXPECT_EQ(temps[1].t_ns - temps[0].t_ns, 1'000'000'000);
  const std::vector<Row> strings = read_all(*s, {status});
  ASSERT_EQ(strings.size(), 3u);
  EXPECT_THAT(strings[1].data, HasSubstr("status 1 written by inswb's tests"));
  const std::vector<Row> both = read_all(*s, {imu2, status});
  EXPECT_EQ(both.size(), n() + 3);
  for (std::size_t k = 1; k < both.size(); ++k) {
    if (both[k].file == both[k - 1].file) {
      EXPECT_GE(both[k].t_ns, both[k - 1].t_ns);  // ORDER BY timestamp, id
    }
  }
}

TEST_F(Rosbag2, BigEndianMessagesAreHandedOverAsStored) {
  const auto s = open_rosbag2(to_bag("be.db3", "--layout foxy --big-endian --zero-stamps"));
  const std::vector<Row> rows = read_all(*s, {0});
  ASSERT_EQ(rows.size(), n());
  EXPECT_EQ(rows[0].data.size(), kImuBytes);
  EXPECT_EQ(rows[0].data.substr(0, 12), std::string(12, '\0'));  // CDR_BE, stamp zero
  EXPECT_EQ(rows[0].t_ns, kT0Ns + log_.t_ns[0] + kRecordLagNs);  // the record time stays
}

TEST_F(Rosbag2, MetadataVersionsAndTheirRefusals) {
  EXPECT_EQ(read_all(*open_rosbag2(to_bag("v9", "--folder --layout iron --metadata-version 9")), {0}).size(), n());
  const auto newer = open_rosbag2(to_bag("v12", "--folder --metadata-version 12"));
  ASSERT_EQ(newer->notes().size(), 1u);
  EXPECT_THAT(newer->notes()[0], HasSubstr("version 12 is newer than the 9"));
  EXPECT_THAT(error_of(to_bag("v3", "--folder --metadata-version 3")), HasSubstr("metadata version 3 (before Foxy)"));
  const std::string storage = error_of(to_bag("bagv2", "--folder --storage-id rosbag_v2"));
  EXPECT_THAT(storage, HasSubstr("metadata.yaml:3:"));
  EXPECT_THAT(storage, HasSubstr("storage 'rosbag_v2' is not read"));
  EXPECT_THAT(error_of(to_bag("lz4", "--folder --compression-mode file --compression-format lz4")),
              HasSubstr("compression format 'lz4' is not read"));
  testsupport::write_text(dir_ / "v9" / "metadata.yaml",
                          "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                          "  compression_mode: FILE\n  relative_file_paths: [v9_0.db3]\n");
  EXPECT_THAT(error_of(dir_ / "v9"), HasSubstr("compression_mode FILE without a compression_format"));
  testsupport::write_text(dir_ / "v9" / "metadata.yaml", "rosbag2_bagfile_information: [1, 2");
  EXPECT_THAT(error_of(dir_ / "v9"), HasSubstr("YAML syntax"));
  testsupport::write_text(dir_ / "v9" / "metadata.yaml", "rosbag2_bagfile_information:\n  version: 5\n");
  EXPECT_THAT(error_of(dir_ / "v9"), HasSubstr("missing key 'rosbag2_bagfile_information.storage_identifier'"));
}

TEST_F(Rosbag2, BrokenFoldersAreRefusedByName) {
  const fs::path split = to_bag("gone", "--folder --split 150");
  fs::remove(split / "gone_1.db3");
  const std::string missing = error_of(split);
  EXPECT_THAT(missing, HasSubstr("gone_1.db3"));
  EXPECT_THAT(missing, HasSubstr("listed in"));
  EXPECT_THAT(missing, HasSubstr("but missing"));

  fs::create_directories(dir_ / "loose");
  fs::copy_file(dir_ / "gone" / "gone_0.db3", dir_ / "loose" / "a.db3");
  EXPECT_THAT(error_of(dir_ / "loose"),
              HasSubstr("a folder without metadata.yaml is not a rosbag2 bag (it holds a.db3"));
  // ... and the .db3 alone reads, its topics from the database itself.
  EXPECT_EQ(open_rosbag2(dir_ / "loose" / "a.db3")->topics().at(0).message_count, 150u);

  // The same topic name with another type in a later file names both files.
  const fs::path mixed = to_bag("mixed", "--folder --split 150");
  python(
      "db = sqlite3.connect(sys.argv[1])\n"
      "db.execute(\"UPDATE topics SET type = 'std_msgs/msg/String'\")\ndb.commit()\n",
      mixed / "mixed_2.db3");
  const std::string types = error_of(mixed);
  EXPECT_THAT(types, HasSubstr("mixed_2.db3"));
  EXPECT_THAT(types, HasSubstr("topic '/imu' is std_msgs/msg/String here but sensor_msgs/msg/Imu in metadata.yaml"));
}

TEST_F(Rosbag2, SqliteFilesThatAreNoBagAreRefusedByName) {
  python(
      "db = sqlite3.connect(sys.argv[1])\ndb.execute('CREATE TABLE cars(id INTEGER PRIMARY KEY, name TEXT)')\n"
      "db.commit()\n",
      dir_ / "cars.db3");
  EXPECT_THAT(error_of(dir_ / "cars.db3"),
              HasSubstr("cars.db3: a SQLite database that is not a rosbag2 bag: no 'topics' table"));
  python(
      "db = sqlite3.connect(sys.argv[1])\n"
      "db.execute('CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, serialization_format TEXT)')\n"
      "db.commit()\n",
      dir_ / "nomsg.db3");
  EXPECT_THAT(error_of(dir_ / "nomsg.db3"), HasSubstr("not a rosbag2 bag: no 'messages' table"));
  python(
      "db = sqlite3.connect(sys.argv[1])\n"
      "db.execute('CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, serialization_format TEXT)')\n"
      "db.execute('CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, data BLOB)')\n"
      "db.commit()\n",
      dir_ / "notype.db3");
  EXPECT_THAT(error_of(dir_ / "notype.db3"), HasSubstr("not a rosbag2 bag: table 'topics' has no column 'type'"));

  // Garbage behind a SQLite header: SQLite's own word, with the file.
  std::string garbage(4096, '\0');
  for (std::size_t k = 0; k < garbage.size(); ++k) garbage[k] = static_cast<char>((k * 7919 + 13) % 251);
  garbage.replace(0, 16, std::string("SQLite format 3\0", 16));
  testsupport::write_text(dir_ / "garbage.db3", garbage);
  const std::string corrupt = error_of(dir_ / "garbage.db3");
  EXPECT_THAT(corrupt, HasSubstr("garbage.db3"));
  EXPECT_THAT(corrupt, HasSubstr("SQLite: "));
  testsupport::write_text(dir_ / "text.db3", "t,gx\n0,1\n");
  EXPECT_THAT(error_of(dir_ / "text.db3"), HasSubstr("not a rosbag2 file"));
}

TEST_F(Rosbag2, AMessageOfNoTopicIsNamedByItsRow) {
  const fs::path db3 = to_bag("orphan.db3", "--layout iron");
  python(
      "db = sqlite3.connect(sys.argv[1])\n"
      "db.execute(\"INSERT INTO messages(topic_id, timestamp, data) VALUES (99, 1700000000000000000, x'0001')\")\n"
      "db.commit()\n",
      db3);
  EXPECT_THAT(error_of(db3), HasSubstr("orphan.db3: messages row " + std::to_string(n() + 1) +
                                       ": topic_id 99 is in no row of the topics table"));
}

// One part at a time: a bag's FILE-compressed files are decompressed when their turn comes and
// their copies removed once read (the hostile pass filled TMPDIR with a copy of every file).
TEST_F(Rosbag2, DecompressedCopiesAreMadeOneAtATimeAndRemovedAlsoOnErrors) {
  const fs::path tmp = dir_ / "tmp";
  fs::create_directories(tmp);
  const ScopedTmpdir scoped(tmp);
  const fs::path bag = to_bag("ztemp", "--folder --split 150 --compression-mode file");
  {
    const auto s = open_rosbag2(bag);
    EXPECT_EQ(temp_copies(tmp), 1u);  // the first file, for the topics' definitions
    std::size_t most = 0, rows = 0;
    s->read({0}, [&](const Message&) { most = std::max(most, temp_copies(tmp)), ++rows; });
    EXPECT_EQ(rows, n());
    EXPECT_EQ(most, 1u);
    EXPECT_EQ(temp_copies(tmp), 0u);  // all read: none kept
  }
  // The third file cut short: the first two were read when the third fails.
  const std::string z = testsupport::slurp(bag / "ztemp_2.db3.zstd");
  testsupport::write_text(bag / "ztemp_2.db3.zstd", z.substr(0, z.size() / 2));
  EXPECT_THAT(error_of(bag), HasSubstr("ztemp_2.db3.zstd: the file ends inside a zstd frame"));
  EXPECT_EQ(temp_copies(tmp), 0u);
  testsupport::write_text(bag / "ztemp_2.db3.zstd", z.substr(0, 4) + std::string(64, 'x'));
  EXPECT_THAT(error_of(bag), HasSubstr("corrupt zstd data"));
  EXPECT_EQ(temp_copies(tmp), 0u);
  // Ctrl-C during a decompression: Cancelled, the copy removed.
  request_cancel();
  EXPECT_THROW(open_rosbag2(bag), Cancelled);
  clear_cancel();
  EXPECT_EQ(temp_copies(tmp), 0u);
}

// A zstd frame header (RFC 8878 §3.1.1.1) announcing `bytes`, then garbage: refused before any
// decompression.
std::string announcing(std::uint64_t bytes) {
  std::string h("\x28\xB5\x2F\xFD\xC0\x00", 6);  // FCS_Field_Size 8 bytes, window 1 KiB
  for (int k = 0; k < 8; ++k) h += static_cast<char>((bytes >> (8 * k)) & 0xFF);
  return h + std::string(64, 'x');
}

TEST_F(Rosbag2, ACopyOverTheBoundOrTheRoomOfTmpdirIsRefusedUpFront) {
  const fs::path bag = to_bag("zbound", "--folder --compression-mode file");
  testsupport::write_text(bag / "zbound_0.db3.zstd", announcing(65ull << 30));
  EXPECT_THAT(error_of(bag), HasSubstr("zbound_0.db3.zstd: announces 69793218560 bytes decompressed: more than the "
                                       "64 GiB a bag file may take"));
  // A copy that would leave less than 1 GiB free in TMPDIR, where the bound allows it.
  for (const fs::path& tmp : {dir_, fs::path("/dev/shm")}) {
    std::error_code ec;
    const std::uintmax_t free_bytes = fs::space(tmp, ec).available;
    if (ec || free_bytes < (1ull << 30) || free_bytes - (512ull << 20) > (64ull << 30)) continue;
    testsupport::write_text(bag / "zbound_0.db3.zstd", announcing(free_bytes - (512ull << 20)));
    const ScopedTmpdir scoped(tmp);
    const std::string room = error_of(bag);
    EXPECT_THAT(room, HasSubstr("zbound_0.db3.zstd: its decompressed copy would leave less than 1 GiB free in the "
                                "temporary folder " +
                                tmp.string()));
    EXPECT_THAT(room, HasSubstr("set TMPDIR to a folder with room"));
    EXPECT_EQ(temp_copies(tmp), 0u);
    return;
  }
  GTEST_SKIP() << "no temporary folder of less than 64 GiB free to try the room check on";
}

// A decompressed file that fills zstd's output window exactly (SQLite files are whole pages: 256
// KiB is two 128 KiB windows) ends with its frame, not inside it.
TEST_F(Rosbag2, AFileOfWholeZstdWindowsDecompresses) {
  const fs::path bag = to_bag("pad", "--folder");
  python(
      "import os, subprocess\np = sys.argv[1] + '/pad_0.db3'\ndb = sqlite3.connect(p)\n"
      "db.execute('CREATE TABLE pad(x BLOB)')\ndb.commit()\n"
      "while os.path.getsize(p) < 262144:\n"
      "    db.execute('INSERT INTO pad VALUES (zeroblob(3000))')\n    db.commit()\n"
      "assert os.path.getsize(p) == 262144, os.path.getsize(p)\ndb.close()\n"
      "subprocess.run(['zstd', '-q', '--rm', '-o', p + '.zstd', p], check=True)\n"
      "m = open(sys.argv[1] + '/metadata.yaml').read()\n"
      "m = m.replace('compression_format: \"\"', 'compression_format: zstd')\n"
      "m = m.replace('compression_mode: \"\"', 'compression_mode: FILE').replace('pad_0.db3', 'pad_0.db3.zstd')\n"
      "open(sys.argv[1] + '/metadata.yaml', 'w').write(m)\n",
      bag);
  ASSERT_TRUE(fs::exists(bag / "pad_0.db3.zstd"));
  EXPECT_EQ(read_all(*open_rosbag2(bag), {0}).size(), n());
}

TEST_F(Rosbag2, ReadOnlyFoldersAndUnclosedRecordingsRead) {
  const fs::path bag = to_bag("ro", "--folder --split 150");
  fs::permissions(bag, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::others_read |
                           fs::perms::group_exec | fs::perms::others_exec);
  EXPECT_EQ(read_all(*open_rosbag2(bag), {0}).size(), n());
  EXPECT_TRUE(fs::exists(bag / "ro_0.db3"));
  EXPECT_FALSE(fs::exists(bag / "ro_0.db3-shm"));  // immutable: nothing written beside the bag
  // A recording killed in WAL mode (rosbag2's resilient preset): the last rows live in the -wal.
  python(
      "import os\ndb = sqlite3.connect(sys.argv[1])\ndb.execute('PRAGMA journal_mode=WAL')\n"
      "db.execute('PRAGMA wal_autocheckpoint=0')\n"
      "db.execute(\"INSERT INTO messages(topic_id, timestamp, data) SELECT topic_id, timestamp + 10000000000, data "
      "FROM messages\")\ndb.commit()\nos._exit(0)\n",
      to_bag("wal.db3", "--layout humble"));
  ASSERT_TRUE(fs::exists(dir_ / "wal.db3-wal"));
  fs::remove(dir_ / "wal.db3-shm");  // the killed writer's
  const auto wal = open_rosbag2(dir_ / "wal.db3");
  EXPECT_EQ(read_all(*wal, {0}).size(), 2 * n());
  ASSERT_EQ(wal->notes().size(), 1u);
  EXPECT_THAT(wal->notes()[0], HasSubstr("wal.db3: the recording was not closed (or is still running): its "
                                         "write-ahead log wal.db3-wal ("));
  EXPECT_THAT(wal->notes()[0], HasSubstr("was read with it; SQLite created wal.db3-shm beside it"));
  // An empty -wal (a recording closed in WAL mode) is no reason to write beside the bag.
  const fs::path closed = to_bag("closed.db3", "--layout iron");
  testsupport::write_text(dir_ / "closed.db3-wal", "");
  const auto c = open_rosbag2(closed);
  EXPECT_EQ(read_all(*c, {0}).size(), n());
  EXPECT_TRUE(c->notes().empty());
  EXPECT_FALSE(fs::exists(dir_ / "closed.db3-shm"));
}

// One file open at a time (a day at --max-bag-duration 60 is 1 440 files; with a handle each, 1 024
// were too many), also while the files list the topics when metadata.yaml does not.
TEST_F(Rosbag2, ASplitBagOfThousandsOfFilesReadsUnderALowFileLimit) {
  constexpr std::size_t kFiles = 1100;
  std::string csv = "t [s],gx [rad/s],gy [rad/s],gz [rad/s],ax [m/s^2],ay [m/s^2],az [m/s^2]\n";
  for (std::size_t k = 0; k < kFiles; ++k) csv += std::to_string(k * 0.005) + ",0.001,0.002,0.003,0.1,0.2,-9.8\n";
  testsupport::write_text(dir_ / "long.csv", csv);
  const fs::path bag = to_bag("thousand", "--folder --split 1", "long.csv");
  const fs::path no_topics = dir_ / "thousand_nt";
  fs::create_directories(no_topics);
  for (std::size_t k = 0; k < kFiles; ++k) {
    const std::string name = "thousand_" + std::to_string(k) + ".db3";
    fs::create_symlink(bag / name, no_topics / name);
  }
  std::string yaml = testsupport::slurp(bag / "metadata.yaml");
  const std::size_t from = yaml.find("  topics_with_message_count:\n"), to = yaml.find("  compression_format:");
  ASSERT_LT(from, to);
  testsupport::write_text(no_topics / "metadata.yaml",
                          yaml.replace(from, to - from, "  topics_with_message_count: []\n"));
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &saved), 0);
  rlimit low = saved;
  low.rlim_cur = std::min<rlim_t>(saved.rlim_cur, 256);
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &low), 0);
  for (const fs::path& b : {bag, no_topics}) {
    try {
      const auto s = open_rosbag2(b);
      ASSERT_EQ(s->topics().size(), 1u);
      EXPECT_EQ(s->topics()[0].message_count, kFiles) << b;  // metadata.yaml's, or COUNT(*) file by file
      const std::vector<Row> rows = read_all(*s, {0});
      ASSERT_EQ(rows.size(), kFiles);
      EXPECT_EQ(rows.back().file, kFiles - 1);
      EXPECT_EQ(rows.back().where, "thousand_1099.db3: messages row 1");
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &saved), 0);
}

// The topics come from metadata.yaml and the first file (before read(), without opening the rest):
// a later file's topic that metadata.yaml omits is noted, not read.
TEST_F(Rosbag2, ATopicOnlyALaterFileHoldsIsNotedNotRead) {
  const fs::path bag = to_bag("renamed", "--folder --split 150");
  python("db = sqlite3.connect(sys.argv[1])\ndb.execute(\"UPDATE topics SET name = '/other'\")\ndb.commit()\n",
         bag / "renamed_2.db3");
  const auto s = open_rosbag2(bag);
  ASSERT_EQ(s->topics().size(), 1u);
  EXPECT_EQ(read_all(*s, {0}).size(), 300u);
  ASSERT_EQ(s->notes().size(), 1u);
  EXPECT_EQ(s->notes()[0],
            "renamed_2.db3: topic '/other' (sensor_msgs/msg/Imu) is not among metadata.yaml's topics: not read");
}

// A file listed twice would be read twice, its times going backwards: refused up front, also
// through a YAML alias, another spelling or a link.
TEST_F(Rosbag2, AFileListedTwiceIsRefused) {
  const fs::path bag = to_bag("twice", "--folder --split 150");
  const std::string yaml = testsupport::slurp(bag / "metadata.yaml");
  const std::string two = "    - twice_0.db3\n    - twice_1.db3\n";
  fs::create_symlink("twice_0.db3", bag / "link.db3");
  struct Case {
    std::string files, error;
  };
  for (const Case& c :
       {Case{"    - twice_0.db3\n    - twice_0.db3\n", "twice_0.db3 is listed twice in metadata.yaml (first at line"},
        Case{"    - &f twice_0.db3\n    - *f\n", "twice_0.db3 is listed twice in metadata.yaml"},
        Case{"    - twice_0.db3\n    - sub/../twice_0.db3\n", "sub/../twice_0.db3 is listed twice in metadata.yaml"},
        Case{"    - twice_0.db3\n    - link.db3\n",
             "link.db3 is listed twice in metadata.yaml: it is the file twice_0.db3 names"}}) {
    testsupport::write_text(bag / "metadata.yaml", replaced(yaml, two, c.files));
    EXPECT_THAT(error_of(bag), HasSubstr(c.error)) << c.files;
  }
}

// rosbag2 lists a bag's files relative to its folder: a path out of it is refused, a link inside
// it may point anywhere, and what is no regular file says so (a FIFO would block the read).
TEST_F(Rosbag2, ListedPathsStayInTheFolderAndAreRegularFiles) {
  const fs::path bag = to_bag("confined", "--folder");
  const fs::path elsewhere = to_bag("elsewhere.db3", "");
  const std::string yaml = testsupport::slurp(bag / "metadata.yaml");
  fs::create_symlink(elsewhere, bag / "link.db3");
  fs::create_symlink("/dev/zero", bag / "zero.db3");
  ASSERT_EQ(::mkfifo((bag / "fifo.db3").c_str(), 0600), 0);
  fs::create_directories(bag / "dir.db3");
  struct Case {
    std::string listed, error;
  };
  for (const Case& c :
       {Case{"/etc/passwd", "metadata.yaml:"}, Case{"/etc/passwd", "'/etc/passwd' is an absolute path"},
        Case{"../elsewhere.db3", "'../elsewhere.db3' lies outside the bag folder"},
        Case{"zero.db3", "zero.db3: listed in"}, Case{"zero.db3", "is not a regular file (a device)"},
        Case{"fifo.db3", "is not a regular file (a FIFO)"}, Case{"dir.db3", "is not a regular file (a folder)"},
        Case{".", "is not a regular file (a folder)"}, Case{"nowhere.db3", "but missing"},
        Case{"link.db3", "no error"}}) {
    testsupport::write_text(bag / "metadata.yaml",
                            replaced(yaml, "    - confined_0.db3\n", "    - " + c.listed + "\n"));
    EXPECT_THAT(error_of(bag), HasSubstr(c.error)) << c.listed;
  }
}

// Iron's message_definitions are matched to the topics by type (10^5 x 10^5 took 53 s pairwise;
// 50 000 x 50 000 opens in 0.15 s by type). No time is asserted here (speed is the benchmarks'):
// the case is kept for its matching of many definitions in reverse order.
TEST_F(Rosbag2, ManyDefinitionsAreMatchedToManyTopicsByType) {
  const fs::path db3 = to_bag("defs.db3", "--layout iron");
  python(
      "db = sqlite3.connect(sys.argv[1])\nn = 50000\n"
      "db.executemany(\"INSERT INTO topics(name, type, serialization_format, offered_qos_profiles, "
      "type_description_hash) VALUES (?, ?, 'cdr', '', '')\", ((f'/t{k}', f'pkg/msg/T{k}') for k in range(n)))\n"
      "db.executemany(\"INSERT INTO message_definitions(topic_type, encoding, encoded_message_definition, "
      "type_description_hash) VALUES (?, 'ros2msg', ?, '')\", "
      "((f'pkg/msg/T{k}', f'int32 a{k}') for k in reversed(range(n))))\ndb.commit()\n",
      db3);
  const auto s = open_rosbag2(db3);
  ASSERT_EQ(s->topics().size(), 50001u);
  EXPECT_EQ(s->topics()[topic_index(*s, "/t31415")].schema, "int32 a31415");
  EXPECT_EQ(s->topics()[topic_index(*s, "/t31415")].schema_encoding, "ros2msg");
  EXPECT_THAT(s->topics()[topic_index(*s, "/imu")].schema, HasSubstr("MSG: std_msgs/Header"));
}

}  // namespace
}  // namespace inswb
