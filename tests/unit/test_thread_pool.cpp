// The worker pool: every task exactly once per run, runs back to back (workers still spinning) and after a
// pause (workers asleep), any thread count, and destruction in either state. Run under ThreadSanitizer by
// `make test` (test-tsan).
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/thread_pool.h"

using namespace phong;

namespace {

void expectEveryTaskOnce(ThreadPool& pool, std::size_t count) {
  std::vector<std::atomic<int>> hits(count);
  std::atomic<int> badWorker{0};
  pool.run(count, [&](std::size_t task, int worker) {
    hits[task].fetch_add(1, std::memory_order_relaxed);
    if (worker < 0 || worker >= pool.size()) badWorker.fetch_add(1);
  });
  for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << "task " << i;
  EXPECT_EQ(badWorker.load(), 0);
}

}  // namespace

TEST(ThreadPool, EveryTaskOnceBackToBackAndAfterSleeping) {
  for (int threads : {1, 2, 7}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int run = 0; run < 300; ++run) expectEveryTaskOnce(pool, static_cast<std::size_t>(run % 37));
    for (int run = 0; run < 5; ++run) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past the spin: the workers sleep
      expectEveryTaskOnce(pool, 100);
    }
  }
}

// A run's results are visible to the caller when run returns (the tasks' plain writes, no atomics).
TEST(ThreadPool, ResultsAreVisibleAfterRun) {
  ThreadPool pool(2);
  std::vector<std::size_t> out(1000);
  for (int round = 0; round < 50; ++round) {
    pool.run(out.size(), [&](std::size_t task, int) {
      volatile std::size_t work = 0;  // long enough that the workers are still busy when the caller is done
      for (int i = 0; i < 2000; ++i) work = work + 1;
      out[task] = task * 3 + static_cast<std::size_t>(round) + (work - work);
    });
    for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], i * 3 + static_cast<std::size_t>(round));
  }
}

TEST(ThreadPool, DestroyedWhileSpinningOrAsleep) {
  for (int i = 0; i < 20; ++i) {
    ThreadPool pool(3);
    expectEveryTaskOnce(pool, 10);  // destroyed right after a run: the workers are spinning
  }
  ThreadPool pool(3);
  expectEveryTaskOnce(pool, 10);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // asleep
}
