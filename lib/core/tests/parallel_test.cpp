#include "fingering/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceAndReportsWorkers) {
  for (int round = 0; round < 20; ++round) {  // OpenMP reuses its threads between loops
    std::vector<int> hits(1000, 0);
    std::vector<std::atomic<int>> by_worker(3);
    parallel_for(hits.size(), 3, [&](std::size_t i, unsigned w) {
      ++hits[i];
      ASSERT_LT(w, 3u);
      ++by_worker[w];
    });
    for (int h : hits) ASSERT_EQ(h, 1);
    int total = 0;
    for (auto& c : by_worker) total += c.load();
    EXPECT_EQ(total, 1000);
  }
}

TEST(ParallelFor, NoMoreWorkersThanItems) {
  std::mutex mutex;
  std::set<unsigned> workers;
  std::vector<int> hits(2, 0);
  parallel_for(hits.size(), 8, [&](std::size_t i, unsigned w) {
    ++hits[i];
    std::lock_guard lock(mutex);
    workers.insert(w);
  });
  EXPECT_EQ(hits, (std::vector<int>{1, 1}));
  for (unsigned w : workers) EXPECT_LT(w, 2u);
}

TEST(ParallelFor, OneThreadRunsInlineInOrder) {
  for (unsigned threads : {0u, 1u}) {  // 0 is taken as 1
    std::vector<std::size_t> order;
    parallel_for(5, threads, [&](std::size_t i, unsigned w) {
      EXPECT_EQ(w, 0u);
      order.push_back(i);
    });
    EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  }
  parallel_for(0, 4, [&](std::size_t, unsigned) { FAIL(); });
}

TEST(ParallelFor, RethrowsTheFirstErrorWithItsType) {
  {
    // One thread runs in order: after item 3 throws, no later item is started.
    int ran = 0;
    EXPECT_THROW(parallel_for(100,
                              1,
                              [&](std::size_t i, unsigned) {
                                ++ran;
                                if (i == 3) throw InputError("item 3");
                              }),
                 InputError);
    EXPECT_EQ(ran, 4);
  }
  // Several threads: the error still reaches the caller as it was thrown (how many other items
  // ran first depends on timing), and the next loop runs in full.
  try {
    parallel_for(100, 2, [&](std::size_t i, unsigned) {
      if (i == 3) throw InputError("item 3");
    });
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "item 3");
  }
  std::atomic<int> after{0};
  parallel_for(10, 2, [&](std::size_t, unsigned) { ++after; });
  EXPECT_EQ(after.load(), 10);
}

TEST(ParallelFor, DefaultThreadsIsAtLeastOne) { EXPECT_GE(default_threads(), 1u); }

}  // namespace
}  // namespace fingering
