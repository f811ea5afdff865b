#include "worker/engine/thread_team.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#include <x86intrin.h>
#endif

namespace rheo::engine {
namespace {

// About 10-20 microseconds of polling before sleeping.
constexpr int kSpins = 500;

// Balance: how far a share moves to the measured rate per sweep, and the
// least share a thread keeps (so that it goes on being measured).
constexpr double kBalanceGain = 0.1;
constexpr double kMinShare = 0.1;  // of an even share
// A block boundary moves only when the shares put it this many items away,
// so that timing noise does not shift it back and forth by one item.
constexpr double kHysteresis = 0.75;

inline void relax() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}

// A clock read on every thread: the caller's reading at a task's
// publication is subtracted from each thread's at its end. The time-stamp
// counter of x86-64 is one clock for all cores on the CPUs this runs on
// (constant_tsc, nonstop_tsc); should a reading still come out at or before
// the publication, that sweep's measurement is dropped (Balance::record).
inline std::uint64_t ticks() {
#if defined(__x86_64__)
  return __rdtsc();
#else
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
#endif
}

}  // namespace

void Balance::split(int threads, int count, std::vector<int>& begin) {
  if (static_cast<int>(share_.size()) != threads || count != count_) {
    share_.assign(static_cast<std::size_t>(threads), 1.0 / threads);
    count_ = count;
    bound_.assign(static_cast<std::size_t>(threads) + 1, -1);
  }
  begin.resize(static_cast<std::size_t>(threads) + 1);
  items_.resize(static_cast<std::size_t>(threads));
  double cum = 0.0;
  begin[0] = 0;
  for (int t = 0; t < threads; ++t) {
    cum += share_[t];
    int e = count;
    if (t + 1 < threads) {
      const double at = cum * count;
      e = bound_[t + 1] >= 0 && std::fabs(at - bound_[t + 1]) <= kHysteresis ? bound_[t + 1]
                                                                              : static_cast<int>(std::lround(at));
      // Every thread gets an item when there are enough (else it could not
      // be measured, and record() would keep the split as it is for good).
      const int rest = threads - t - 1;
      if (count >= threads)
        e = std::clamp(e, begin[t] + 1, count - rest);
      else
        e = std::clamp(e, begin[t], count);
    }
    begin[t + 1] = bound_[t + 1] = e;
    items_[t] = e - begin[t];
  }
}

void Balance::record(const std::vector<double>& ticks) {
  const std::size_t threads = share_.size();
  if (ticks.size() != threads || items_.size() != threads) return;
  double total = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    if (items_[t] <= 0 || !(ticks[t] > 0.0)) return;  // a thread without a measurement: keep the split
    total += items_[t] / ticks[t];
  }
  // The targets: each thread's rate over the total, raised to the least
  // share where below it (the others scaled down to make room, which may
  // take one just above the least share a little below it), so they sum to
  // 1, as the shares do, which start even and move towards them.
  const double floor = kMinShare / static_cast<double>(threads);
  target_.resize(threads);
  double low = 0.0, high = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    target_[t] = items_[t] / ticks[t] / total;
    if (target_[t] < floor)
      low += floor;
    else
      high += target_[t];
  }
  for (std::size_t t = 0; t < threads; ++t) {
    const double target = target_[t] < floor ? floor : target_[t] * (1.0 - low) / high;
    share_[t] = (1.0 - kBalanceGain) * share_[t] + kBalanceGain * target;
  }
}

ThreadTeam::ThreadTeam(int threads)
    : threads_(threads < 1 ? 1 : threads),
      begin_(static_cast<std::size_t>(threads_) + 1, 0),
      ticks_(static_cast<std::size_t>(threads_)),
      ticks_out_(static_cast<std::size_t>(threads_), 0.0) {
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

void ThreadTeam::do_block(int t) {
  const int b = begin_[t], e = begin_[t + 1];
  if (!timed_) {
    if (b < e) body_(ctx_, b, e);
    return;
  }
  if (b < e) body_(ctx_, b, e);
  ticks_[t].value = ticks();
}

void ThreadTeam::run(int count, Body body, void* ctx, Balance* balance) {
  body_ = body;
  ctx_ = ctx;
  timed_ = balance != nullptr;
  if (balance) {
    balance->split(threads_, count, begin_);
  } else {
    for (int t = 0; t <= threads_; ++t) begin_[t] = static_cast<int>(static_cast<long long>(count) * t / threads_);
  }
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  const std::uint64_t published = timed_ ? ticks() : 0;
  generation_.fetch_add(1);  // seq_cst: publishes the task, ordered before the sleeper check
  if (sleepers_.load() > 0) {
    { std::lock_guard<std::mutex> lock(mutex_); }
    wake_.notify_all();
  }
  do_block(0);
  for (int spin = 0; spin < kSpins && pending_.load(std::memory_order_acquire) != 0; ++spin) relax();
  if (pending_.load(std::memory_order_acquire) != 0) {
    caller_sleeping_.store(true);  // seq_cst, before the re-check under the lock
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
    caller_sleeping_.store(false);
  }
  if (balance) {
    // From the task's publication to each thread's end: a worker's wake-up
    // counts against it, so the split evens out the ends, not the blocks.
    for (int t = 0; t < threads_; ++t)
      ticks_out_[t] = ticks_[t].value > published ? static_cast<double>(ticks_[t].value - published) : 0.0;
    balance->record(ticks_out_);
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
    do_block(t);
    if (pending_.fetch_sub(1) == 1 && caller_sleeping_.load()) {  // the last one wakes a sleeping caller
      { std::lock_guard<std::mutex> lock(mutex_); }
      done_.notify_one();
    }
  }
}

}  // namespace rheo::engine
