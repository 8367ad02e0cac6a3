#include <algorithm>
#include <atomic>
#include <exception>
#include <inswb/devices/parallel.hpp>
#include <thread>
#include <vector>

namespace inswb {

int hardware_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

int parallel_workers(std::size_t n, int threads) {
  return static_cast<int>(
      std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), n)));
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t item, int worker)>& job) {
  const int workers = parallel_workers(n, threads);
  std::vector<std::exception_ptr> failure(n);
  std::atomic<std::size_t> next{0}, first_failure{n};
  auto work = [&](int worker) {
    for (std::size_t i = next++; i < n; i = next++) {
      if (i > first_failure) continue;
      try {
        job(i, worker);
      } catch (...) {
        failure[i] = std::current_exception();
        for (std::size_t f = first_failure; i < f && !first_failure.compare_exchange_weak(f, i);) {
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  if (first_failure < n) std::rethrow_exception(failure[first_failure]);
}

}  // namespace inswb
