#pragma once
// One job running on its own thread, and the mailbox between it and the
// socket thread: the runner's hooks post progress and checkpoints, the socket
// thread takes them; a stop request goes the other way (RunHooks::should_stop).

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/messages.h"
#include "worker/process/worker_process.h"

namespace rheo {

class JobThread {
 public:
  struct Finished {
    std::optional<Result> result;  // unset when the runner threw
    std::string error;             // what it threw
    std::optional<Configuration> final_state;  // RunHooks::on_final_state, when the runner gave one
  };
  struct Posted {
    std::optional<Progress> progress;                    // latest only
    std::vector<std::pair<Blob, Progress>> checkpoints;  // in order
    std::optional<Finished> finished;                         // after every checkpoint
  };

  // `wake_fd` (an eventfd, or -1) is written whenever a checkpoint or the
  // end is posted, so the socket thread's poll returns at once.
  // `threads`: the engine threads the job starts with (set_threads changes
  // them while it runs; the runner picks the value up between stretches).
  // `on_snapshot` (optional) receives the job's snapshot configuration
  // (RunHooks::on_snapshot). `start`: a warm start's configuration (a fresh
  // start only, run_job's `start`).
  JobThread(JobExecutor executor, JobSpec spec, std::optional<Blob> resume, std::optional<Configuration> start,
            double checkpoint_interval_s,
            double progress_interval_s, int wake_fd = -1, int threads = 1,
            std::function<void(const Configuration&)> on_snapshot = {});
  ~JobThread();  // asks the runner to stop and waits
  JobThread(const JobThread&) = delete;
  JobThread& operator=(const JobThread&) = delete;

  void request_stop() { stop_ = true; }
  void set_threads(int t) { threads_ = t; }
  // Takes everything posted since the last call.
  Posted take();
  bool done() const { return done_; }

 private:
  void post_progress(const Progress& p);
  void post_checkpoint(const Blob& b, const Progress& p);
  void wake();

  int wake_fd_ = -1;
  std::atomic<bool> stop_{false}, done_{false};
  std::atomic<int> threads_{1};
  std::mutex mutex_;
  Posted posted_;
  std::thread thread_;
};

}  // namespace rheo
