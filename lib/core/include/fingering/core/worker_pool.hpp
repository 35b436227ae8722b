#pragma once
// The toolkit's one pool of worker threads. for_each(n, fn) runs fn(i, worker) for every i in
// [0, n), handing indices out one at a time (an atomic counter), so a slow item never stalls a
// static split; `worker` (0 .. size()-1) indexes per-worker state such as an interface extractor
// or a reused buffer. The calling thread is worker 0, so a pool of one thread runs everything
// inline and starts no thread at all. Threads are started once and reused by every for_each.
//
// **Example**:
//   WorkerPool pool(threads);
//   std::vector<Extractor> per_worker(pool.size(), Extractor(options));
//   pool.for_each(frames.size(), [&](std::size_t i, unsigned w) { out[i] =
//   per_worker[w](frames[i]); });
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fingering {

class WorkerPool {
 public:
  using Task = std::function<void(std::size_t index, unsigned worker)>;

  /// `threads` >= 1 (0 is taken as 1).
  explicit WorkerPool(unsigned threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned size() const { return static_cast<unsigned>(threads_.size()) + 1; }

  /// Runs task(i, worker) for i in [0, n) and returns when all are done. If tasks throw, the
  /// first exception is rethrown here once every worker has stopped; the indices not yet handed
  /// out are skipped. Not reentrant: one for_each at a time per pool.
  void for_each(std::size_t n, const Task& task);

 private:
  void work(unsigned worker);
  void run_items(unsigned worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const Task* task_ = nullptr;
  std::size_t count_ = 0;
  std::size_t next_ = 0;        // next index to hand out (under mutex_)
  std::size_t generation_ = 0;  // bumped by every for_each, so workers see new work
  unsigned busy_ = 0;           // workers still inside the current for_each
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace fingering
