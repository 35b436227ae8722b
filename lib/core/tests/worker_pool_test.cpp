#include "fingering/core/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <set>
#include <stdexcept>
#include <vector>

namespace fingering {
namespace {

TEST(WorkerPool, RunsEveryIndexOnceAndReportsWorkers) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.size(), 3u);
  for (int round = 0; round < 20; ++round) {  // the same threads serve every call
    std::vector<int> hits(1000, 0);
    std::vector<std::atomic<int>> by_worker(pool.size());
    pool.for_each(hits.size(), [&](std::size_t i, unsigned w) {
      ++hits[i];
      ASSERT_LT(w, pool.size());
      ++by_worker[w];
    });
    for (int h : hits) ASSERT_EQ(h, 1);
    int total = 0;
    for (auto& c : by_worker) total += c.load();
    EXPECT_EQ(total, 1000);
  }
}

TEST(WorkerPool, OneThreadRunsInlineInOrder) {
  WorkerPool pool(0);  // taken as 1
  EXPECT_EQ(pool.size(), 1u);
  std::vector<std::size_t> order;
  pool.for_each(5, [&](std::size_t i, unsigned w) {
    EXPECT_EQ(w, 0u);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  pool.for_each(0, [&](std::size_t, unsigned) { FAIL(); });
}

TEST(WorkerPool, RethrowsTheFirstErrorAndStaysUsable) {
  {
    // One thread runs in order: after item 3 throws, no later item is started.
    WorkerPool pool(1);
    int ran = 0;
    EXPECT_THROW(pool.for_each(100,
                               [&](std::size_t i, unsigned) {
                                 ++ran;
                                 if (i == 3) throw std::runtime_error("item 3");
                               }),
                 std::runtime_error);
    EXPECT_EQ(ran, 4);
  }
  // Several threads: the error still reaches the caller (how many other items ran first depends
  // on timing), and the pool serves the next call in full.
  WorkerPool pool(2);
  EXPECT_THROW(pool.for_each(100,
                             [&](std::size_t i, unsigned) {
                               if (i == 3) throw std::runtime_error("item 3");
                             }),
               std::runtime_error);
  std::atomic<int> after{0};
  pool.for_each(10, [&](std::size_t, unsigned) { ++after; });
  EXPECT_EQ(after.load(), 10);
}

}  // namespace
}  // namespace fingering
