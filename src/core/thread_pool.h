// A fixed pool of worker threads that lives as long as its owner: no thread is created per frame.
//
// run(count, fn) calls fn(task, worker) for every task in [0, count) on all threads (the calling thread is
// worker 0 and takes part), handing out tasks one at a time from an atomic counter, and returns when all
// have finished. Between runs a worker spins for 30 microseconds before it sleeps, and so does the caller
// waiting for the workers (unless there are more threads than processors): a frame is three runs in quick
// succession, and waking a sleeping thread costs tens of microseconds on a virtual machine. Which worker runs which task varies from run to run; callers that need identical output
// for any thread count must make each task's result depend on the task index only.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace phong {

class ThreadPool {
 public:
  // `threads` in total, the caller included; 0 means one per hardware thread.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  void run(std::size_t count, const std::function<void(std::size_t task, int worker)>& fn);

 private:
  void workerLoop(int worker);
  void work(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;  // bumped for every run; guarded by mutex_
  std::atomic<std::uint64_t> published_{0};  // generation_, for workers that spin instead of waiting
  std::atomic<bool> stop_{false};
  std::atomic<int> active_{0};    // workers still in the current run
  bool spin_ = true;              // not when there are more threads than processors
  const std::function<void(std::size_t, int)>* job_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
};

}  // namespace phong
