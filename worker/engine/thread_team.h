#pragma once
// A small team of threads for the engine's parallel sweeps (docs/model.md
// "Contact kernel and threads"). parallel_for(count, f) calls f(begin, end)
// on contiguous blocks of [0, count) split over the team, the calling thread
// taking the first block, and returns when every block is done.
//
// Waiting spins briefly (about 10-20 microseconds), then sleeps on a
// condition variable, workers and caller alike: on cores of its own a step's
// three sweeps synchronise in microseconds, and on a shared, oversubscribed
// machine a waiting thread gives its core to the teammate it waits for
// instead of spinning through its timeslice (docs/performance.md).
//
// Which thread runs which block never changes a result: the engine's sweeps
// write disjoint outputs per chunk and sum in a fixed order.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace rheo::engine {

class ThreadTeam {
 public:
  explicit ThreadTeam(int threads = 1);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return threads_; }

  template <class F>
  void parallel_for(int count, F&& f) {
    if (threads_ == 1 || count <= 1) {
      f(0, count);
      return;
    }
    run(count, [](void* ctx, int b, int e) { (*static_cast<F*>(ctx))(b, e); }, &f);
  }

 private:
  using Body = void (*)(void*, int, int);
  void run(int count, Body body, void* ctx);
  void worker(int t);
  void block(int t, int& b, int& e) const;

  int threads_ = 1;
  std::vector<std::thread> pool_;
  // The published task.
  Body body_ = nullptr;
  void* ctx_ = nullptr;
  int count_ = 0;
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
