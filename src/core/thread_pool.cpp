// The worker pool (thread_pool.h).
#include "core/thread_pool.h"

#include <algorithm>
#include <chrono>

namespace phong {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  if (threads <= 0) threads = 1;
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  // WebAssembly without shared memory (the web build, docs/web.md): std::thread cannot start a thread
  // there, so the caller is the only worker, whatever was asked.
  threads = 1;
#endif
  // With more threads than processors a spinning thread would hold a processor another one needs.
  spin_ = threads <= static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { workerLoop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true, std::memory_order_relaxed);
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

namespace {

// How long a thread spins before it sleeps.
constexpr auto kSpin = std::chrono::microseconds(30);

inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins while `waiting()` holds, for at most kSpin (the clock is read every 16 pauses: a pause takes from
// some tens to ~150 cycles, depending on the processor). Returns whether it still holds.
template <class F>
bool spinWhile(F&& waiting) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  while (waiting()) {
    for (int i = 0; i < 16; ++i) pause();
    if (std::chrono::steady_clock::now() >= deadline) return waiting();
  }
  return false;
}

}  // namespace

void ThreadPool::run(std::size_t count, const std::function<void(std::size_t, int)>& fn) {
  if (workers_.empty() || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) fn(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    active_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    ++generation_;
    published_.store(generation_, std::memory_order_release);  // job_, count_, next_ and active_ with it
  }
  start_.notify_all();
  work(0);
  const bool busy = spin_ ? spinWhile([this] { return active_.load(std::memory_order_acquire) != 0; })
                          : active_.load(std::memory_order_acquire) != 0;
  if (busy) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return active_.load(std::memory_order_acquire) == 0; });
  }
  job_ = nullptr;
}

void ThreadPool::work(int worker) {
  // job_ and count_ were published (published_, release) before this run's generation became visible.
  for (std::size_t task; (task = next_.fetch_add(1, std::memory_order_relaxed)) < count_;) (*job_)(task, worker);
}

void ThreadPool::workerLoop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    if (spin_)
      spinWhile([&] { return published_.load(std::memory_order_acquire) == seen && !stop_.load(std::memory_order_relaxed); });
    if (published_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_.load(std::memory_order_relaxed) || generation_ != seen; });
    }
    if (stop_.load(std::memory_order_relaxed)) return;
    seen = published_.load(std::memory_order_acquire);
    work(worker);
    // The caller checks active_ under the mutex before it sleeps: notifying under it cannot be missed.
    if (active_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_one();
    }
  }
}

}  // namespace phong
