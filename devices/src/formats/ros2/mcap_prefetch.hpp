#pragma once
// Private: chunks' records decompressed ahead while the chunks before them are read.
// Decompression and the CRC of zstd chunks are a third of the time of reading an MCAP; on a
// second core they overlap with decoding the messages (the CSV reader uses two cores too). The
// chunks go to the worker in batches of about 1 MiB: small chunks (32 KiB) handed over one by one
// cost more in waking a thread than they save.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "mcap_records.hpp"

namespace inswb::detail::ros2::mcap {

class ChunkPrefetcher {
 public:
  /// `bytes`: the file's; `place`: its records' (for the messages of errors); `batch_bytes`: the
  /// decompressed bytes handed over at once.
  ChunkPrefetcher(std::string_view bytes, Place place, std::uint64_t batch_bytes = std::uint64_t{1} << 20);
  ~ChunkPrefetcher();
  ChunkPrefetcher(const ChunkPrefetcher&) = delete;
  ChunkPrefetcher& operator=(const ChunkPrefetcher&) = delete;

  /// The records of the Chunk record `r` (chunk_records' result; the view stays valid until the
  /// next call), decompressed ahead when `r` is the chunk the worker expected. An error of a
  /// chunk read ahead is thrown only when the pass reaches that chunk, as without the worker.
  std::string_view records_of(const Record& r);

 private:
  struct Item {
    Record chunk;
    std::string_view records;
    std::exception_ptr error;
    std::unique_ptr<std::string> buffer = std::make_unique<std::string>();
  };
  struct Batch {
    std::vector<Item> items;
    std::size_t used = 0;  // items the pass has taken
  };

  std::vector<Record> chunks_after(std::uint64_t from) const;
  void post(std::vector<Record> chunks);
  void wait_idle();
  void work();

  std::string_view bytes_;
  Place place_;
  std::uint64_t batch_bytes_;
  Batch current_;     // the pass's
  Batch ahead_;       // the worker's, while busy_
  std::string lone_;  // a chunk the worker did not expect, decompressed here
  std::mutex mutex_;
  std::condition_variable changed_;
  bool posted_ = false, busy_ = false, stop_ = false;
  std::thread worker_;
};

}  // namespace inswb::detail::ros2::mcap
