#include "worker/process/job_thread.h"

#include <unistd.h>

#include <cstdint>

namespace rheo {

JobThread::JobThread(JobExecutor executor, JobSpec spec, std::optional<Blob> resume,
                     std::optional<Configuration> start, double checkpoint_interval_s,
                     double progress_interval_s, int wake_fd, int threads,
                     std::function<void(const Configuration&)> on_snapshot)
    : wake_fd_(wake_fd), threads_(threads) {
  thread_ = std::thread([this, executor = std::move(executor), spec = std::move(spec), resume = std::move(resume),
                         start = std::move(start), checkpoint_interval_s, progress_interval_s, on_snapshot = std::move(on_snapshot)] {
    RunHooks hooks;
    hooks.on_progress = [this](const Progress& p) { post_progress(p); };
    hooks.progress_interval_s = progress_interval_s;
    hooks.on_checkpoint = [this](const Blob& b, const Progress& p) { post_checkpoint(b, p); };
    hooks.checkpoint_interval_s = checkpoint_interval_s;
    hooks.should_stop = [this] { return stop_.load(); };
    hooks.on_snapshot = on_snapshot;
    hooks.threads = [this] { return threads_.load(); };
    Finished f;
    hooks.on_final_state = [&f](const Configuration& c) { f.final_state = c; };
    try {
      f.result = executor(spec, hooks, resume ? &*resume : nullptr, start ? &*start : nullptr);
    } catch (const std::exception& e) {
      f.error = e.what();
    } catch (...) {
      f.error = "unknown exception";
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      posted_.finished = std::move(f);
    }
    done_ = true;
    wake();
  });
}

JobThread::~JobThread() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void JobThread::post_progress(const Progress& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  posted_.progress = p;
}

void JobThread::post_checkpoint(const Blob& b, const Progress& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  posted_.progress = p;
  posted_.checkpoints.emplace_back(b, p);
  wake();
}

void JobThread::wake() {
  if (wake_fd_ < 0) return;
  const std::uint64_t one = 1;
  // An eventfd write of 8 bytes cannot be short; a full counter cannot happen.
  [[maybe_unused]] const auto n = ::write(wake_fd_, &one, sizeof one);
}

JobThread::Posted JobThread::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  Posted out = std::move(posted_);
  posted_ = Posted{};
  return out;
}

}  // namespace rheo
