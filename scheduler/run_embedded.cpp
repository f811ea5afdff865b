#include "scheduler/run_embedded.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/job_json.h"
#include "common/stop_signals.h"
#include "scheduler/broker.h"
#include "scheduler/plan.h"
#include "scheduler/run_progress.h"
#include "scheduler/store.h"
#include "scheduler/store_commands.h"

extern char** environ;

namespace rheo {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string find_worker_binary(const std::string& configured) {
  if (!configured.empty()) return fs::exists(configured) ? configured : std::string();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (const fs::path& p : {self.parent_path() / "rheosweep-worker",
                            self.parent_path().parent_path() / "worker" / "rheosweep-worker"})
    if (fs::exists(p)) return p.string();
  return {};
}

namespace {

constexpr const char* kRunDirPrefix = "rheosweep-run-";
constexpr const char* kRunDirPid = "run.pid";  // the owning `run`, while it lives

// Directories of earlier runs that died without cleaning up (kill -9): their
// pid file names a process that no longer exists. A directory kept on
// purpose ("all workers exited; logs in DIR") has no pid file and stays.
void remove_stale_run_dirs(const fs::path& tmp) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(tmp, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kRunDirPrefix, 0) != 0 || !entry.is_directory(ec)) continue;
    std::ifstream in(entry.path() / kRunDirPid);
    long pid = 0;
    if (!(in >> pid) || pid <= 0) continue;
    if (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove_all(entry.path(), rm);
  }
}

// A private directory for the ipc socket and the workers' logs.
struct RunDir {
  fs::path path;
  RunDir() {
    const fs::path tmp = fs::temp_directory_path();
    remove_stale_run_dirs(tmp);
    std::string tmpl = (tmp / (std::string(kRunDirPrefix) + "XXXXXX")).string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary directory in " + tmp.string());
    path = tmpl;
    std::ofstream(path / kRunDirPid) << getpid() << "\n";
  }
  ~RunDir() {
    std::error_code ec;
    if (!keep) fs::remove_all(path, ec);
    else fs::remove(path / kRunDirPid, ec);
  }
  bool keep = false;
};

// One embedded `run` per store: an exclusive flock on STORE.run-lock, held
// for the life of the process (the kernel drops it when the process dies,
// kill -9 included). The file holds the holder's pid for the message.
class RunLock {
 public:
  explicit RunLock(const std::string& db) : path_(db + ".run-lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      error_ = "--db " + db + ": cannot open the run lock " + path_ + ": " + std::strerror(errno);
      return;
    }
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {0};
      const auto n = pread(fd_, buf, sizeof buf - 1, 0);
      const std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
      error_ = "--db " + db + ": another `rheosweep run` (pid " + holder.substr(0, holder.find_first_of("\n")) +
               ") is running on this store; wait for it to finish or stop it (Ctrl-C) first";
      ::close(fd_);
      fd_ = -1;
      return;
    }
    const std::string pid = std::to_string(getpid()) + "\n";
    if (ftruncate(fd_, 0) == 0) {
      [[maybe_unused]] const auto w = pwrite(fd_, pid.data(), pid.size(), 0);
    }
  }
  ~RunLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the flock
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  const std::string& error() const { return error_; }

 private:
  std::string path_, error_;
  int fd_ = -1;
};

pid_t spawn_worker(const std::string& binary, const std::string& endpoint, const RunOptions& o, int k, int threads,
                   const fs::path& log) {
  // --parent-pid: the worker dies with us (PR_SET_PDEATHSIG); and should
  // that miss, --exit-on-silence ends it once the broker has been quiet for
  // a while (it beats every second).
  std::vector<std::string> args = {binary, "--connect", endpoint, "--checkpoint-interval",
                                   std::to_string(o.checkpoint_interval_s), "--worker-id",
                                   "run-" + std::to_string(getpid()) + "-" + std::to_string(k), "--parent-pid",
                                   std::to_string(getpid()), "--exit-on-silence", "20",
                                   // Beside the DB, where `rheosweep report` looks (docs/report.md).
                                   "--snapshot-dir", o.db + ".snapshots", "--threads", std::to_string(threads)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  // Own process group: a terminal's Ctrl-C reaches us, and we stop the
  // workers in order (checkpoint, hand back) while the broker still listens.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

// Sends SIGTERM to every live worker and waits up to `grace` for them.
void stop_workers(std::vector<pid_t>& pids, std::chrono::milliseconds grace) {
  for (pid_t p : pids)
    if (p > 0) kill(p, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + grace;
  for (pid_t& p : pids) {
    while (p > 0) {
      int status = 0;
      const pid_t r = waitpid(p, &status, WNOHANG);
      if (r == p || r < 0) {
        p = -1;
        break;
      }
      if (std::chrono::steady_clock::now() > until) {
        kill(p, SIGKILL);
        waitpid(p, &status, 0);
        p = -1;
        break;
      }
      std::this_thread::sleep_for(20ms);
    }
  }
}

int live_workers(std::vector<pid_t>& pids) {
  int n = 0;
  for (pid_t& p : pids) {
    if (p <= 0) continue;
    int status = 0;
    if (waitpid(p, &status, WNOHANG) == p) p = -1;
    else ++n;
  }
  return n;
}

}  // namespace

int run_embedded(const RunOptions& o) {
  if (o.sweep.empty()) {
    std::cerr << "--sweep: a sweep name is required\n";
    return 2;
  }
  if (o.workers < 0 || o.workers > 4096) {
    std::cerr << "--workers: must be in [0, 4096] (0: one per core) (got " << o.workers << ")\n";
    return 2;
  }
  if (!(o.checkpoint_interval_s > 0)) {
    std::cerr << "--checkpoint-interval: must be > 0 seconds (got " << o.checkpoint_interval_s << ")\n";
    return 2;
  }
  schedule::Order order = schedule::Order::lpt;
  try {
    order = schedule::order_from_string("--order", o.order);
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  if (o.threads_per_job < 0 || o.threads_per_job > 1024) {
    std::cerr << "--threads-per-job: must be in [0, 1024] (0: the cores divided among the workers) (got "
              << o.threads_per_job << ")\n";
    return 2;
  }
  const std::string binary = find_worker_binary(o.worker_binary);
  if (binary.empty()) {
    std::cerr << "rheosweep-worker not found next to rheosweep or in ../worker/ (give --worker-binary PATH)\n";
    return 1;
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int k = o.workers > 0 ? o.workers : cores;
  const int threads = o.threads_per_job > 0 ? o.threads_per_job : std::max(1, cores / k);

  RunLock lock(o.db);
  if (!lock.error().empty()) {
    std::cerr << lock.error() << "\n";
    return 1;
  }
  std::optional<RunDir> run_dir;
  try {
    run_dir.emplace();
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  RunDir& dir = *run_dir;
  // The broker's log goes to a file: the terminal shows progress instead.
  auto previous_logger = spdlog::default_logger();
  auto file_logger = std::make_shared<spdlog::logger>(
      "run", std::make_shared<spdlog::sinks::basic_file_sink_mt>((dir.path / "scheduler.log").string()));
  file_logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(file_logger);
  struct RestoreLogger {
    std::shared_ptr<spdlog::logger> l;
    ~RestoreLogger() { spdlog::set_default_logger(l); }
  } restore{previous_logger};

  std::optional<Store> store;
  try {
    store.emplace(o.db);
    if (!o.specs.empty()) {
      if (!o.variant) refuse_changed_settings(*store, o.sweep, o.specs);
      const auto c = store->submit(o.sweep, o.specs, o.warm_start);
      std::cout << "sweep " << o.sweep << ": " << c.added << " new jobs, " << c.existing << " already in " << o.db
                << "\n";
    } else if (!store->has_sweep(o.sweep)) {
      std::cerr << "--sweep: no sweep named \"" << o.sweep << "\" in " << o.db
                << "; give a grid (--phi and --rate, or a grid file) to create it\n";
      return 2;
    } else if (o.warm_start) {
      store->set_warm_start(o.sweep, true);
    }
    if (store->warm_start(o.sweep)) std::cout << "warm start: each phi chain runs from high to low rate\n";
    // Nobody else works on this file in embedded mode: jobs left running by
    // an earlier, interrupted run are re-queued with their checkpoints.
    const auto requeued = store->resume(o.sweep, /*include_live_leases=*/true);
    if (!requeued.empty()) std::cout << "resuming " << requeued.size() << " interrupted jobs\n";
  } catch (const JobError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const StoreError& e) {
    std::cerr << "--db " << o.db << ": " << e.what() << "\n";
    return 2;
  }

  const auto& stop = install_stop_signals();
  zmq::context_t ctx;
  BrokerOptions bo;
  bo.bind = "ipc://" + (dir.path / "broker.ipc").string();
  bo.policy.lease_s = o.lease_s;
  bo.policy.order = order;
  std::optional<Store> broker_store;
  std::optional<Broker> broker;
  try {
    broker_store.emplace(o.db);
    broker.emplace(*broker_store, ctx, bo);
  } catch (const std::exception& e) {
    // A bind error (an ipc path too long for TMPDIR, ...) or a store that
    // cannot be opened: nothing has started yet.
    std::cerr << "rheosweep run: cannot start the broker on " << bo.bind << ": " << e.what() << "\n";
    return 1;
  }
  std::atomic<bool> broker_stop{false};
  std::thread broker_thread([&] {
    try {
      broker->run(broker_stop);
    } catch (const std::exception& e) {
      spdlog::error("broker: stopped: {}", e.what());
    }
  });

  // Whatever ends this scope (an exception included): the workers are
  // stopped while the broker listens, then the broker thread is joined, so
  // nothing is left running and std::terminate never runs.
  std::vector<pid_t> pids;
  struct Teardown {
    std::vector<pid_t>& pids;
    std::atomic<bool>& broker_stop;
    std::thread& broker_thread;
    ~Teardown() {
      stop_workers(pids, 15s);
      broker_stop = true;
      if (broker_thread.joinable()) broker_thread.join();
    }
  };
  int code = 0;
  try {
    Teardown teardown{pids, broker_stop, broker_thread};
    for (int w = 0; w < k; ++w)
      pids.push_back(
          spawn_worker(binary, broker->endpoint(), o, w, threads, dir.path / ("worker-" + std::to_string(w) + ".log")));

    ProgressView view(std::cout, o.tty ? *o.tty : isatty(STDOUT_FILENO) == 1);
    // The ETA is the cost model's (scheduler/plan.h): what is left, predicted
    // and played out on the k workers in the broker's order; recomputed every
    // 2 s, since it reads every unfinished job of the sweep.
    std::optional<double> eta;
    auto eta_at = std::chrono::steady_clock::now() - 1h;
    for (;;) {
      StatusReport rep = store->status(o.sweep, 50);
      if (std::chrono::steady_clock::now() - eta_at >= 2s) {
        eta_at = std::chrono::steady_clock::now();
        try {
          const auto e = predict_eta(*store, o.sweep, k, order);
          eta = e ? std::optional<double>(e->seconds) : std::nullopt;
        } catch (const std::exception& e) {
          spdlog::warn("run: ETA: {}", e.what());
          eta.reset();
        }
      }
      rep.eta_s = eta;
      view.show(rep);
      const auto left = rep.counts.at(JobState::queued) + rep.counts.at(JobState::running);
      if (left == 0) break;
      if (stop) {
        code = 130;
        break;
      }
      if (live_workers(pids) == 0) {
        dir.keep = true;
        std::cerr << "all workers exited; logs in " << dir.path.string() << "\n";
        code = 1;
        break;
      }
      std::this_thread::sleep_for(250ms);
    }
    // Workers checkpoint and hand back their jobs while the broker listens.
    stop_workers(pids, 15s);
    view.finish(store->status(o.sweep, 50));
  } catch (const std::exception& e) {
    // Teardown has stopped the workers and joined the broker by now.
    std::cerr << "rheosweep run: " << e.what() << "; workers stopped, running jobs handed back\n";
    return 1;
  }
  if (code == 130) {
    std::cout << "interrupted: running jobs were checkpointed and handed back; run the same command to resume\n";
    return code;
  }
  print_results_table(std::cout, *store, o.sweep);
  return code;
}

int run_command(const GridArgs& grid, RunOptions options) {
  // `rheosweep run --sweep NAME` alone carries on with a sweep already in the
  // file: nothing to submit, run_embedded re-queues and resumes it.
  if (grid.sweep && !grid.grid_file && !grid.phi && !grid.rate && grid.set.empty()) {
    options.sweep = *grid.sweep;
    return run_embedded(options);
  }
  try {
    SweepRequest req = build_sweep(grid);
    options.sweep = req.sweep;
    options.specs = std::move(req.specs);
  } catch (const GridError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const JobError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return run_embedded(options);
}

}  // namespace rheo
