#pragma once
// Items 0..n−1 shared out over worker threads, each worker taking the next unstarted item.
#include <cstddef>
#include <functional>

namespace inswb {

/// Runs job(item, worker) for every item on min(threads, n) workers (worker 0 is the calling
/// thread; `worker` < that count, for per-worker buffers). Items are started in increasing order;
/// after an item throws, later items are not started, and the exception of the lowest failing item
/// is rethrown once every worker has stopped: the error a sequential loop would have met first.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t item, int worker)>& job);

/// The cores this machine offers (at least 1): the default for work that takes no thread count.
int hardware_threads();

/// The number of workers parallel_for uses.
int parallel_workers(std::size_t n, int threads);

}  // namespace inswb
