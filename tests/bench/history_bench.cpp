// The cost of recording into the history (docs/history.md "Scale"), Google Benchmark; not part of
// ctest. Run: bash tests/bench/run_history_bench.sh. Sessions per second one store takes, side by side:
//   BM_Record/sqlite     a WAL file in a fresh temp folder, opened as inswb opens it (synchronous left at
//                        SQLite's default)
//   BM_Record/postgres   the database at $INSWB_BENCH_PG (skipped when unset)
// each from 1 and from 8 writers, every writer with its own connection as a writer process has, recording
// what `inswb run datasets/demo/session.yaml` records (6 stages, 39 figures) under a key of its own.
// After each run the store is read back: a session missing or incomplete aborts the benchmark.
#include <benchmark/benchmark.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <inswb/session/history_store.hpp>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace {
using namespace inswb::session;
namespace fs = std::filesystem;

enum class Backend { kSqlite, kPostgres };

// This process's: record keys, serials and the SQLite folder never meet those of an earlier run.
const std::uint64_t kNonce = [] {
  std::random_device rd;
  const auto now = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  return (static_cast<std::uint64_t>(rd()) << 32 ^ rd()) ^ now;
}();

// As long as a sha256 in hex, the record keys' and the files' digests.
std::string hex64(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  char s[65];
  std::snprintf(s, sizeof s, "%016llx%016llx%016llx%016llx", static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b), static_cast<unsigned long long>(c),
                static_cast<unsigned long long>(d));
  return s;
}

constexpr std::size_t kStages = 6, kFigures = 39;

// The demo session's record (recorder.cpp, history.cpp's figures_of) with figures of its magnitudes.
HistorySession demo_record(const std::string& serial, std::uint64_t writer) {
  HistorySession s;
  s.serial = serial;
  s.name = "IMU500 (simulated)";
  s.date = "2026-12-16";
  s.operator_name = "demo";
  s.recorded_at = "2026-12-24T16:36:55Z";
  s.session_file = "/lab/datasets/demo/session.yaml";
  s.out_dir = "/lab/runs/" + serial;
  s.inswb_version = "0.1.0";
  const std::pair<const char*, std::vector<const char*>> stages[kStages] = {
      {"accel", {"accel_calibration.json"}},
      {"gyro", {"gyro_calibration.json"}},
      {"allan", {"allan.csv", "imu.yaml", "noise.json"}},
      {"align", {"alignment.csv", "alignment.json", "inspect.json", "preprocessing.csv"}},
      {"export", {"kalibr_imu_chain.yaml", "kfgins_imu.yaml"}},
      {"report", {"report.pdf"}}};
  std::uint64_t n = 0;
  for (const auto& [stage, files] : stages) {
    HistoryStage st;
    st.stage = stage;
    st.verdict = "ok";
    st.files = nlohmann::json::object();
    for (const char* f : files) st.files[f] = hex64(kNonce, writer, ++n, 0);
    if (st.stage == "allan") st.confidence = 0.682689492137086;  // 1σ two-sided, the default level
    s.stages.push_back(st);
  }
  std::mt19937_64 rng(writer);
  std::normal_distribution<double> spread(1.0, 0.1);
  const auto add = [&](const std::string& stage, const std::string& name, const char* unit, double scale) {
    s.figures.push_back({stage, name, unit, scale * spread(rng), 0.01 * scale * spread(rng)});
  };
  const char* axes[] = {"x", "y", "z"};
  for (const auto& [stage, bias_unit, bias] : {std::tuple{"accel", "m/s^2", 2e-3}, {"gyro", "rad/s", 5e-6}}) {
    for (const char* a : axes) {
      add(stage, std::string("bias_") + a, bias_unit, bias);
      add(stage, std::string("scale_factor_") + a, "1", 1.0);
    }
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        if (r != k && (std::string(stage) == "gyro" || k < r))  // the accelerometer defines the body frame
          add(stage, std::string("misalignment_") + axes[r] + axes[k], "rad", 1e-4);
  }
  for (const auto& [triad, white_unit, white, bi_unit, bi] :
       {std::tuple{"accel", "m/s^2/sqrt(Hz)", 3.3e-4, "m/s^2", 1.4e-4},
        {"gyro", "rad/s/sqrt(Hz)", 1.5e-6, "rad/s", 1e-6}})
    for (const char* a : axes) {
      add("allan", std::string(triad) + "_" + a + ".white", white_unit, white);
      add("allan", std::string(triad) + "_" + a + ".bias_instability", bi_unit, bi);
    }
  for (const char* angle : {"roll", "pitch", "yaw"}) add("align", angle, "rad", 1e-2);
  for (const char* a : axes) add("align", std::string("gyro_bias_") + a, "rad/s", 5e-6);
  return s;
}

// The SQLite file, in a folder made for this process and removed at its exit. Made here, once: the
// writers that create a file at the same instant may meet "database is locked" from its switch to
// WAL, which the busy timeout does not cover, and this measures recording.
struct SqliteFolder {
  fs::path dir = fs::temp_directory_path() / ("inswb-history-bench." + hex64(kNonce, 0, 0, 0).substr(0, 16));
  fs::path file = dir / "history.sqlite";
  SqliteFolder() {
    fs::create_directories(dir);
    open_history(history_location(file.string()), HistoryAccess::kWrite);
  }
  ~SqliteFolder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::string location_of(Backend backend) {
  if (backend == Backend::kPostgres) {
    const char* url = std::getenv("INSWB_BENCH_PG");
    return url ? url : "";
  }
  static const SqliteFolder folder;
  return folder.file.string();
}

// Shared by one run's writers: each writes its slot before the start barrier and counts inside the
// loop; thread 0 reads them after the end barrier, then clears them (Google Benchmark's barriers
// order all of it; the next run's threads start after this run's have ended).
std::array<std::string, 64> g_serials;
std::atomic<long long> g_added{0}, g_writers{0};
std::atomic<bool> g_failed{false};

// Thread 0, once every writer is done: the store must hold each session recorded, whole.
void check_stored(benchmark::State& state, HistoryStore& store, const std::string& shown) {
  const long long recorded = g_added.load(), iterations = static_cast<long long>(state.iterations()) * state.threads();
  long long stored = 0;
  for (int t = 0; t < state.threads(); ++t)
    for (const HistorySession& s : store.sessions(g_serials[static_cast<std::size_t>(t)]))
      stored += s.stages.size() == kStages && s.figures.size() == kFigures;
  if (stored != recorded || recorded != iterations) {
    std::fprintf(stderr, "history_bench: %s holds %lld whole sessions of the %lld recorded in %lld iterations\n",
                 shown.c_str(), stored, recorded, iterations);
    std::abort();
  }
  state.counters["stored"] = static_cast<double>(stored);
}

void BM_Record(benchmark::State& state, Backend backend) {
  const std::uint64_t writer = static_cast<std::uint64_t>(++g_writers);
  const std::string serial = "BENCH-" + hex64(kNonce, 0, 0, 0).substr(0, 8) + "-" + std::to_string(writer);
  g_serials[static_cast<std::size_t>(state.thread_index())] = serial;
  std::string shown = backend == Backend::kSqlite ? "the SQLite history" : "$INSWB_BENCH_PG";
  std::unique_ptr<HistoryStore> store;
  try {  // a writer process's connection, made before it records
    const std::string given = location_of(backend);
    if (given.empty()) throw std::runtime_error("INSWB_BENCH_PG not set");
    const HistoryLocation at = history_location(given);
    shown = at.shown;
    store = open_history(at, HistoryAccess::kWrite);
  } catch (const std::exception& e) {  // skipped: KeepRunning still meets the other writers' barriers
    g_failed = true;
    state.SkipWithError(e.what());
  }
  HistorySession record = demo_record(serial, writer);
  std::uint64_t n = 0;
  while (state.KeepRunning()) {
    record.record_key = hex64(kNonce, writer, ++n, 1);
    try {
      if (!store->record(record).added) throw std::runtime_error("a new key was taken for one already held");
      ++g_added;
    } catch (const std::exception& e) {  // ends this writer's loop; the others finish theirs
      g_failed = true;
      state.SkipWithError(e.what());
    }
  }
  state.SetItemsProcessed(state.iterations());
  if (state.thread_index() != 0) return;
  if (store && !g_failed) check_stored(state, *store, shown);  // a failed run says so already
  g_added = 0;
  g_failed = false;
}
BENCHMARK_CAPTURE(BM_Record, sqlite, Backend::kSqlite)->Threads(1)->Threads(8)->UseRealTime()->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Record, postgres, Backend::kPostgres)->Threads(1)->Threads(8)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
