#include "worker/engine/thread_team.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace rheo::engine {
namespace {

// About 10-20 microseconds of polling before sleeping.
constexpr int kSpins = 500;

inline void relax() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}

}  // namespace

ThreadTeam::ThreadTeam(int threads) : threads_(threads < 1 ? 1 : threads) {
  for (int t = 1; t < threads_; ++t) pool_.emplace_back([this, t] { worker(t); });
}

ThreadTeam::~ThreadTeam() {
  quit_.store(true);
  generation_.fetch_add(1);
  {
    std::lock_guard<std::mutex> lock(mutex_);
  }
  wake_.notify_all();
  for (auto& th : pool_) th.join();
}

void ThreadTeam::block(int t, int& b, int& e) const {
  const long long n = count_;
  b = static_cast<int>(n * t / threads_);
  e = static_cast<int>(n * (t + 1) / threads_);
}

void ThreadTeam::run(int count, Body body, void* ctx) {
  body_ = body;
  ctx_ = ctx;
  count_ = count;
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  generation_.fetch_add(1);  // seq_cst: publishes the task, ordered before the sleeper check
  if (sleepers_.load() > 0) {
    { std::lock_guard<std::mutex> lock(mutex_); }
    wake_.notify_all();
  }
  int b, e;
  block(0, b, e);
  if (b < e) body(ctx, b, e);
  for (int spin = 0; spin < kSpins && pending_.load(std::memory_order_acquire) != 0; ++spin) relax();
  if (pending_.load(std::memory_order_acquire) != 0) {
    caller_sleeping_.store(true);  // seq_cst, before the re-check under the lock
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
    caller_sleeping_.store(false);
  }
}

void ThreadTeam::worker(int t) {
  std::uint64_t seen = 0;
  while (true) {
    std::uint64_t g = generation_.load(std::memory_order_acquire);
    for (int spin = 0; g == seen && spin < kSpins; ++spin) {
      relax();
      g = generation_.load(std::memory_order_acquire);
    }
    if (g == seen) {
      sleepers_.fetch_add(1);  // seq_cst, before the re-check under the lock
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
      lock.unlock();
      sleepers_.fetch_sub(1);
      g = generation_.load(std::memory_order_acquire);
    }
    seen = g;
    if (quit_.load()) return;
    int b, e;
    block(t, b, e);
    if (b < e) body_(ctx_, b, e);
    if (pending_.fetch_sub(1) == 1 && caller_sleeping_.load()) {  // the last one wakes a sleeping caller
      { std::lock_guard<std::mutex> lock(mutex_); }
      done_.notify_one();
    }
  }
}

}  // namespace rheo::engine
