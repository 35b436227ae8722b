#include "fingering/core/parallel.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>

namespace fingering {

unsigned default_threads() { return static_cast<unsigned>(std::max(1, omp_get_max_threads())); }

void parallel_for(std::size_t n, unsigned threads, const ParallelTask& task) {
  if (n == 0) return;
  const auto team = static_cast<int>(std::min<std::size_t>(std::max(1u, threads), n));
  if (team == 1) {
    for (std::size_t i = 0; i < n; ++i) task(i, 0);
    return;
  }
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const auto count = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(team) schedule(dynamic, 1)
  for (std::int64_t i = 0; i < count; ++i) {
    if (failed.load(std::memory_order_relaxed)) continue;  // an item threw: start no other
    try {
      task(static_cast<std::size_t>(i), static_cast<unsigned>(omp_get_thread_num()));
    } catch (...) {
#pragma omp critical(fingering_parallel_for_error)
      {
        if (!error) error = std::current_exception();
      }
      failed.store(true, std::memory_order_relaxed);
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace fingering
