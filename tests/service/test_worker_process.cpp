// The worker process's conversation (run_worker) against a real broker and
// SQLite file, with a stand-in runner so that each case takes about a second:
// results delivered and stored, a stop request that checkpoints and hands the
// job back, a result that waits out a scheduler restart, cancel, idle exit.

#include <catch2/catch.hpp>

#include "tests/service/service_fixture.h"

using namespace rheo;
using namespace rheo::test;

namespace {

// Stands in for run_job: "integrates" for `duration` in 10 ms steps,
// reporting progress, checkpointing on the hooks' interval and when asked to
// stop, and returns a valid result. The checkpoint is a runner checkpoint the
// scheduler accepts (test_checkpoint) whose engine part is the step, so a
// resumed run can be recognised.
int step_of(const JobSpec& spec, const Blob& checkpoint) { return decode_checkpoint(spec, checkpoint).engine.at(0); }

struct FakeRunner {
  std::chrono::milliseconds duration{300};
  std::atomic<int> runs{0}, resumed{0};

  JobExecutor executor() {
    return [this](const JobSpec& spec, const RunHooks& hooks, const Blob* resume, const Configuration*) {
      ++runs;
      int step = 0;
      if (resume) {
        ++resumed;
        step = step_of(spec, *resume);
      }
      auto last_cp = std::chrono::steady_clock::now();
      const int steps = static_cast<int>(duration.count() / 10);
      for (; step < steps; ++step) {
        Progress p{Phase::transient, spec.run.strain_max * step / steps, spec.run.strain_max, step, std::nullopt, 0.0};
        if (hooks.should_stop && hooks.should_stop()) {
          hooks.on_checkpoint(test_checkpoint(job_to_json(spec), static_cast<std::uint8_t>(step)), p);
          Result r = fake_result(spec, Status::budget_exhausted);
          r.reason = "interrupted";
          return r;
        }
        if (hooks.on_progress) hooks.on_progress(p);
        if (hooks.checkpoint_interval_s > 0 && std::chrono::steady_clock::now() - last_cp >
                                                    std::chrono::duration<double>(hooks.checkpoint_interval_s)) {
          hooks.on_checkpoint(test_checkpoint(job_to_json(spec), static_cast<std::uint8_t>(step)), p);
          last_cp = std::chrono::steady_clock::now();
        }
        std::this_thread::sleep_for(10ms);
      }
      return fake_result(spec);
    };
  }
};

WorkerOptions worker_options(const std::string& endpoint) {
  WorkerOptions o;
  o.endpoint = endpoint;
  o.checkpoint_interval_s = 0.1;
  o.progress_interval_s = 0.05;
  o.idle_exit_s = 1.0;
  return o;
}

BrokerOptions broker_options(const TempDir& dir) {
  BrokerOptions o;
  o.bind = "ipc://" + dir / "b.ipc";
  o.policy.lease_s = 30;
  return o;
}

struct WorkerThread {
  std::atomic<bool> stop{false};
  std::atomic<int> exit_code{-1};
  std::thread thread;
  WorkerThread(WorkerOptions o, JobExecutor exec) {
    thread = std::thread([this, o, exec] { exit_code = run_worker(o, stop, exec); });
  }
  ~WorkerThread() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  void join() { thread.join(); }
};

}  // namespace

TEST_CASE("a worker runs queued jobs, its checkpoints and results are stored, and it exits when idle",
          "[service][worker]") {
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01), small_job(0.8, 0.02)});
  BrokerThread broker(dir / "s.db", broker_options(dir));
  FakeRunner runner;
  WorkerThread w(worker_options(broker.endpoint()), runner.executor());
  w.join();  // idle_exit_s = 1 after the queue ran dry
  CHECK(w.exit_code == 0);
  CHECK(runner.runs == 2);
  for (const auto& row : store.results({})) {
    CHECK(row.state == JobState::done);
    CHECK(row.has_result);
    REQUIRE(store.checkpoint(row.job_id));  // 300 ms at 0.1 s intervals: checkpoints were sent
  }
}

TEST_CASE("a stop request checkpoints the running job, hands it back and exits, the next worker resumes it",
          "[service][worker]") {
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  BrokerThread broker(dir / "s.db", broker_options(dir));
  FakeRunner runner;
  runner.duration = 2000ms;
  std::string job_id;
  {
    WorkerThread w(worker_options(broker.endpoint()), runner.executor());
    REQUIRE(eventually([&] {
      auto rows = store.results({});
      return rows.size() == 1 && rows[0].state == JobState::running && store.checkpoint(rows[0].job_id);
    }));
    job_id = store.results({})[0].job_id;
    w.stop = true;  // what SIGTERM sets
    w.join();
    CHECK(w.exit_code == 0);
  }
  const auto row = store.job(job_id);
  CHECK(row->state == JobState::queued);  // handed back, not waiting for a lease to expire
  const auto cp = store.checkpoint(job_id);
  REQUIRE(cp);
  const int stopped_at = step_of(job_from_json(small_job(0.8, 0.01)), cp->blob);
  CHECK(stopped_at > 0);

  runner.duration = 500ms;
  WorkerThread next(worker_options(broker.endpoint()), runner.executor());
  next.join();
  CHECK(runner.resumed == 1);
  CHECK(store.job(job_id)->state == JobState::done);
}

TEST_CASE("a result produced while the scheduler is down is delivered after it restarts on the same file",
          "[service][worker]") {
  TempDir dir;
  {
    Store store(dir / "s.db");
    store.submit("s", {small_job(0.8, 0.01)});
  }
  FakeRunner runner;
  runner.duration = 1500ms;
  auto broker = std::make_unique<BrokerThread>(dir / "s.db", broker_options(dir));
  WorkerOptions o = worker_options(broker->endpoint());
  o.idle_exit_s = 1.0;
  WorkerThread w(o, runner.executor());
  Store store(dir / "s.db");
  REQUIRE(eventually([&] { return store.results({})[0].state == JobState::running; }));
  broker.reset();  // the scheduler is gone; the job finishes meanwhile
  std::this_thread::sleep_for(2000ms);
  CHECK(store.results({})[0].state == JobState::running);
  broker = std::make_unique<BrokerThread>(dir / "s.db", broker_options(dir));
  // Silence for kLiveness heartbeats, 1 s backoff, re-hello, resend: a few seconds.
  REQUIRE(eventually([&] { return store.results({})[0].state == JobState::done; }, 10000ms));
  w.join();
  CHECK(runner.runs == 1);  // delivered, not run again
}

TEST_CASE("a cancelled job is stopped on its worker and its output discarded", "[service][worker]") {
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  BrokerThread broker(dir / "s.db", broker_options(dir));
  FakeRunner runner;
  runner.duration = 20000ms;
  const auto t0 = std::chrono::steady_clock::now();
  WorkerThread w(worker_options(broker.endpoint()), runner.executor());
  REQUIRE(eventually([&] { return store.results({})[0].state == JobState::running; }));
  CHECK(store.cancel("s") == 1);
  w.join();  // the next heartbeat is refused with cancel; then idle for 1 s
  CHECK(std::chrono::steady_clock::now() - t0 < 10000ms);
  CHECK(store.results({})[0].state == JobState::cancelled);
  CHECK_FALSE(store.result_json(store.results({})[0].job_id));
}

TEST_CASE("with a spool directory an undelivered result survives the worker's restart", "[service][worker]") {
  TempDir dir;
  {
    Store store(dir / "s.db");
    store.submit("s", {small_job(0.8, 0.01)});
  }
  FakeRunner runner;
  runner.duration = 800ms;
  auto broker = std::make_unique<BrokerThread>(dir / "s.db", broker_options(dir));
  WorkerOptions o = worker_options(broker->endpoint());
  o.spool_dir = dir / "spool";
  o.shutdown_grace_s = 0.5;
  Store store(dir / "s.db");
  {
    WorkerThread w(o, runner.executor());
    REQUIRE(eventually([&] { return store.results({})[0].state == JobState::running; }));
    broker.reset();  // nobody to deliver to
    REQUIRE(eventually([&] {
      return std::filesystem::exists(dir / "spool") && !std::filesystem::is_empty(dir / "spool");
    }));
    w.stop = true;  // gives up after the grace; the result stays in the spool
  }
  CHECK(store.results({})[0].state == JobState::running);
  broker = std::make_unique<BrokerThread>(dir / "s.db", broker_options(dir));
  WorkerThread again(o, runner.executor());
  REQUIRE(eventually([&] { return store.results({})[0].state == JobState::done; }));
  again.join();
  CHECK(runner.runs == 1);  // delivered from the spool, not run again
  CHECK(std::filesystem::is_empty(dir / "spool"));
}

TEST_CASE("a spool that cannot be written is logged and the result still delivered", "[service][worker]") {
  // The spool write fails (here: a directory sits where the file goes, as a
  // full disk would fail the write). Before, the unchecked write and the
  // throwing rename ended the worker with std::terminate, result undelivered.
  LogCapture log;
  TempDir dir;
  Store store(dir / "s.db");
  store.submit("s", {small_job(0.8, 0.01)});
  const std::string job_id = store.results({})[0].job_id;
  fs::create_directories(dir.path / "spool" / (job_id + ".1.result.json") / "occupied");
  BrokerThread broker(dir / "s.db", broker_options(dir));
  FakeRunner runner;
  runner.duration = 200ms;
  WorkerOptions o = worker_options(broker.endpoint());
  o.spool_dir = dir / "spool";
  WorkerThread w(o, runner.executor());
  w.join();
  CHECK(w.exit_code == 0);
  CHECK(store.job(job_id)->state == JobState::done);
  CHECK(log.contains("cannot spool the result of job " + job_id));
  CHECK_FALSE(fs::exists(dir.path / "spool" / (job_id + ".1.result.json.tmp")));
}
