#pragma once
// A small team of threads for the engine's parallel sweeps (docs/model.md
// "Contact kernel and threads"). parallel_for(count, f) calls f(begin, end)
// on contiguous blocks of [0, count) split over the team, the calling thread
// taking the first block, and returns when every block is done.
//
// Waiting spins briefly (about 10-20 microseconds), then sleeps on a
// condition variable, workers and caller alike: on cores of its own a step's
// sweeps synchronise in microseconds, and on a shared, oversubscribed
// machine a waiting thread gives its core to the teammate it waits for
// instead of spinning through its timeslice (docs/performance.md).
//
// Which thread runs which block never changes a result: the engine's sweeps
// write disjoint outputs per chunk and sum in a fixed order. So the split
// may follow the threads' measured speed (Balance, below) without touching
// the bits.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace rheo::engine {

// A split of a sweep's items over the team that follows when each thread
// ended its block the last times (timing-based balancing, as in
// LAMMPS's `balance ... weight time`): a thread on a slower core, or whose
// items cost more, gets fewer items. Each thread's share moves a tenth of
// the way to its measured rate (items per unit time) over the team's total
// rate after every sweep, so a core that stays slower is followed within
// tens of steps and a single interrupted sweep moves the split little; a
// boundary moves only when the shares put it most of an item away. Every
// thread keeps a share of at least a tenth of an even one, and at least one
// item when there are as many items as threads, so it goes on being
// measured. One per sweep of a step: the sweeps' items cost differently.
class Balance {
 public:
  // The blocks of `count` items over `threads`: thread t gets [begin[t],
  // begin[t + 1]). An even split until a measurement came in, and again
  // when count or threads changed.
  void split(int threads, int count, std::vector<int>& begin);
  // The ticks from the start of the sweep that split() made to each
  // thread's end of its block.
  void record(const std::vector<double>& ticks);
  // Each thread's share of the items (for tests).
  const std::vector<double>& shares() const { return share_; }

 private:
  std::vector<double> share_;   // sums to 1
  std::vector<int> items_;      // per thread, of the last split
  std::vector<double> target_;  // scratch of record()
  std::vector<int> bound_;      // the last split's boundaries (-1: none yet)
  int count_ = -1;
};

class ThreadTeam {
 public:
  explicit ThreadTeam(int threads = 1);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return threads_; }

  // With a Balance, the blocks follow it and each thread's time is recorded
  // into it; without one, the blocks are even.
  template <class F>
  void parallel_for(int count, F&& f, Balance* balance = nullptr) {
    if (threads_ == 1 || count <= 1) {
      f(0, count);
      return;
    }
    using Fn = std::remove_reference_t<F>;
    void* ctx = const_cast<void*>(static_cast<const void*>(&f));
    run(count, [](void* c, int b, int e) { (*static_cast<Fn*>(c))(b, e); }, ctx, balance);
  }

 private:
  using Body = void (*)(void*, int, int);
  void run(int count, Body body, void* ctx, Balance* balance);
  void worker(int t);
  void do_block(int t);

  int threads_ = 1;
  std::vector<std::thread> pool_;
  // The published task: thread t runs [begin_[t], begin_[t + 1]).
  Body body_ = nullptr;
  void* ctx_ = nullptr;
  std::vector<int> begin_;
  bool timed_ = false;
  struct alignas(64) Ticks {
    std::uint64_t value = 0;
  };
  std::vector<Ticks> ticks_;  // per thread: when it ended its block of the last timed task
  std::vector<double> ticks_out_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<bool> caller_sleeping_{false};
  std::condition_variable done_;
  std::atomic<bool> quit_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
};

}  // namespace rheo::engine
