#include "mcap_prefetch.hpp"

#include "mcap_file.hpp"

namespace inswb::detail::ros2::mcap {
namespace {

constexpr std::size_t kMaxBatchChunks = 64;
// How far past a chunk the next is looked for: message indexes sit between chunks; a file whose
// chunks lie further apart is read without the worker's help, not slower.
constexpr int kLookAheadRecords = 64;

}  // namespace

ChunkPrefetcher::ChunkPrefetcher(std::string_view bytes, Place place, std::uint64_t batch_bytes)
    : bytes_(bytes), place_(std::move(place)), batch_bytes_(batch_bytes), worker_([this] { work(); }) {}

ChunkPrefetcher::~ChunkPrefetcher() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void ChunkPrefetcher::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return stop_ || posted_; });
    if (stop_) return;
    posted_ = false;
    lock.unlock();
    for (Item& item : ahead_.items) {
      try {
        item.records = chunk_records(item.chunk, parse_chunk(item.chunk, place_), place_, *item.buffer);
      } catch (...) {
        item.error = std::current_exception();
      }
    }
    lock.lock();
    busy_ = false;
    changed_.notify_all();
  }
}

void ChunkPrefetcher::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
}

// The chunks that follow `from`, up to about batch_bytes_ decompressed (a chunk whose header does
// not parse ends the batch: the worker then meets its error, in its turn).
std::vector<Record> ChunkPrefetcher::chunks_after(std::uint64_t from) const {
  std::vector<Record> chunks;
  std::uint64_t bytes = 0;
  Record r;
  for (int seen = 0; seen < kLookAheadRecords && frame(bytes_, from, r) == Framing::kWhole; from = r.end()) {
    if (r.op == kDataEnd || r.op == kFooter || r.op == 0) break;
    if (r.op != kChunk) {
      ++seen;
      continue;
    }
    chunks.push_back(r);
    seen = 0;
    try {
      bytes += parse_chunk(r, place_).uncompressed_bytes;
    } catch (const std::exception&) {
      break;
    }
    if (bytes >= batch_bytes_ || chunks.size() == kMaxBatchChunks) break;
  }
  return chunks;
}

void ChunkPrefetcher::post(std::vector<Record> chunks) {
  if (chunks.empty()) return;
  ahead_.used = 0;
  ahead_.items.resize(chunks.size());  // the items keep their buffers from batch to batch
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    ahead_.items[i].chunk = chunks[i];
    ahead_.items[i].records = {};
    ahead_.items[i].error = nullptr;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    posted_ = busy_ = true;
  }
  changed_.notify_all();
}

std::string_view ChunkPrefetcher::records_of(const Record& r) {
  if (current_.used == current_.items.size()) {  // the batch is read: take the worker's
    wait_idle();
    std::swap(current_, ahead_);  // the items' buffers trade places, their bytes stay put
    if (current_.used < current_.items.size() && current_.items[current_.used].chunk.offset == r.offset)
      post(chunks_after(current_.items.back().chunk.end()));
  }
  if (current_.used < current_.items.size() && current_.items[current_.used].chunk.offset == r.offset) {
    const Item& item = current_.items[current_.used++];
    if (item.error) std::rethrow_exception(item.error);
    return item.records;
  }
  // Not the chunk expected (the first, or the pass went another way): read it here, and have the
  // worker start after it.
  wait_idle();
  current_.items.clear();
  current_.used = 0;
  const std::string_view records = chunk_records(r, parse_chunk(r, place_), place_, lone_);
  post(chunks_after(r.end()));
  return records;
}

}  // namespace inswb::detail::ros2::mcap
