#include "fingering/core/worker_pool.hpp"

#include <algorithm>

namespace fingering {

WorkerPool::WorkerPool(unsigned threads) {
  const unsigned n = std::max(1u, threads);
  threads_.reserve(n - 1);
  for (unsigned w = 1; w < n; ++w) threads_.emplace_back([this, w] { work(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

// Takes indices until none are left. The mutex is held only to hand out an index; items are
// coarse (a frame, a snapshot), so the lock costs nothing next to them.
void WorkerPool::run_items(unsigned worker) {
  while (true) {
    std::size_t i;
    {
      std::lock_guard lock(mutex_);
      if (next_ >= count_) return;
      i = next_++;
    }
    try {
      (*task_)(i, worker);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
      next_ = count_;  // nobody starts another item
    }
  }
}

void WorkerPool::work(unsigned worker) {
  std::size_t seen = 0;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    run_items(worker);
    {
      std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_all();
    }
  }
}

void WorkerPool::for_each(std::size_t n, const Task& task) {
  if (n == 0) return;
  {
    std::lock_guard lock(mutex_);
    task_ = &task;
    count_ = n;
    next_ = 0;
    error_ = nullptr;
    busy_ = static_cast<unsigned>(threads_.size());
    ++generation_;
  }
  wake_.notify_all();
  run_items(0);
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return busy_ == 0; });
    task_ = nullptr;
    error = error_;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace fingering
