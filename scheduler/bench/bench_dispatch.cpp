// Dispatch throughput (docs/performance.md, "Dispatch throughput"): how many
// jobs per second the broker hands out and how many results per second it
// stores, with trivial jobs, so that the figure is the service's overhead
// (ZeroMQ round trips, SQLite transactions) rather than physics.
//
// A store file in a temporary directory gets --jobs distinct jobs (seeds
// 1..N); a broker serves it on ipc; --workers worker sessions (the same
// run_worker as rheosweep-worker, on threads of this process) take the jobs.
// Each job runs either the real runner on a tiny job (n = 64, strain_max
// --strain) or, with --stub, returns a canned result at once.
//
//   bench_dispatch --jobs 500 --workers 4
//   bench_dispatch --jobs 2000 --workers 8 --stub

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/result.h"
#include "scheduler/broker.h"
#include "scheduler/store.h"
#include "worker/process/worker_process.h"
#include "worker/run/job_runner.h"

using namespace rheo;
namespace fs = std::filesystem;
using clk = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app{"bench_dispatch: jobs dispatched and results stored per second, trivial jobs"};
  int jobs = 500, workers = 4;
  double strain = 0.01;
  bool stub = false;
  app.add_option("--jobs", jobs, "jobs in the sweep")->check(CLI::Range(1, 1000000));
  app.add_option("--workers", workers, "worker sessions")->check(CLI::Range(1, 256));
  app.add_option("--strain", strain, "run.strain_max of each job (real runner)");
  app.add_flag("--stub", stub, "canned results instead of the runner");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  std::string tmpl = (fs::temp_directory_path() / "rheo-bench-XXXXXX").string();
  const fs::path dir = mkdtemp(tmpl.data());
  const std::string db = (dir / "bench.db").string();
  Store store(db);
  std::vector<nlohmann::json> specs;
  for (int k = 1; k <= jobs; ++k)
    specs.push_back({{"phi", 0.8}, {"rate", 0.01}, {"n", 64}, {"seed", k}, {"observables", {"flow"}},
                     {"run", {{"strain_max", strain}, {"strain_transient_min", strain / 2}}}});
  const auto t_submit = clk::now();
  store.submit("bench", specs);
  const double submit_s = std::chrono::duration<double>(clk::now() - t_submit).count();

  JobExecutor exec = run_job;
  if (stub) {
    exec = [](const JobSpec& spec, const RunHooks&, const Blob*, const Configuration*) {
      Result r;
      r.status = Status::budget_exhausted;
      r.strain = spec.run.strain_max;
      r.steps = 1;
      r.observables["sigma"] = {1.0, 0.1, 1.0};
      r.job = spec;
      r.provenance = current_provenance();
      return r;
    };
  }

  zmq::context_t ctx;
  Store broker_store(db);
  BrokerOptions bo;
  bo.bind = "ipc://" + (dir / "b.ipc").string();
  Broker broker(broker_store, ctx, bo);
  std::atomic<bool> stop_broker{false}, stop_workers{false};
  const auto t0 = clk::now();
  std::thread bt([&] { broker.run(stop_broker); });
  std::vector<std::thread> ws;
  for (int w = 0; w < workers; ++w) {
    WorkerOptions o;
    o.endpoint = broker.endpoint();
    o.worker_id = "bench-" + std::to_string(w);
    o.checkpoint_interval_s = 3600;
    ws.emplace_back([o, &stop_workers, exec] { run_worker(o, stop_workers, exec); });
  }
  // Done when every job is final (polled at 10 ms; the poll itself is a read).
  for (;;) {
    const auto rep = store.status(std::string("bench"), 1);
    if (rep.counts.at(JobState::done) + rep.counts.at(JobState::failed) == jobs) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const double wall = std::chrono::duration<double>(clk::now() - t0).count();
  stop_workers = true;
  for (auto& t : ws) t.join();
  stop_broker = true;
  bt.join();
  const auto& c = broker.counters();
  std::printf("jobs %d  workers %d  runner %s  strain_max %g  cores %u\n", jobs, workers, stub ? "stub" : "run_job",
              strain, std::thread::hardware_concurrency());
  std::printf("submit            %.3f s (%.0f jobs/s)\n", submit_s, jobs / submit_s);
  std::printf("dispatched        %lld in %.3f s: %.1f jobs/s\n", static_cast<long long>(c.dispatched), wall,
              c.dispatched / wall);
  std::printf("results stored    %lld in %.3f s: %.1f results/s\n", static_cast<long long>(c.results_stored), wall,
              c.results_stored / wall);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return c.results_stored == jobs ? 0 : 1;
}
