// lease_next in a warm-start sweep of 10^5 queued jobs (docs/store.md,
// "Scale"): the broker's own call, with its hold-back test
// (warm_start::held_back) and the lpt pick, as Broker::dispatch makes it.
// A grid of --phis x --rates jobs (default 1000 x 100) is submitted with warm
// start on, then --leases leases are taken one after another; each leased
// job is completed (a canned converged result), so later leases see chains
// under way. Prints the submit time and, per lease, wall and CPU time of
// the lease_next call (median and max), so two builds can be compared side
// by side on a loaded machine by CPU time.
//
//   bench_lease_warm --phis 1000 --rates 100 --leases 20 [--db FILE]

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "common/job_json.h"
#include "common/result_json.h"
#include "scheduler/lease_order.h"
#include "scheduler/store.h"
#include "scheduler/warm_start_dispatch.h"

using namespace rheo;
namespace fs = std::filesystem;
using clk = std::chrono::steady_clock;

namespace {

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string canned_result(const nlohmann::json& spec) {
  Result r;
  r.status = Status::converged;
  r.strain = 2.0;
  r.steady_state_strain = 0.5;
  r.steps = 4000;
  r.wall_s = 1.0;
  r.particle_steps_per_s = 3e7;
  r.target_met = true;
  r.job = job_from_json(spec);
  r.observables["sigma"] = {2e-4, 4e-6, 40.0};
  r.provenance = current_provenance();
  return result_to_json(r).dump();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_lease_warm: lease_next with warm-start holds at 10^5 queued jobs"};
  int phis = 1000, rates = 100, leases = 20;
  std::string db;
  app.add_option("--phis", phis, "phi values (chains)")->check(CLI::Range(1, 100000));
  app.add_option("--rates", rates, "rates per chain")->check(CLI::Range(1, 10000));
  app.add_option("--leases", leases, "leases to time")->check(CLI::Range(1, 100000));
  app.add_option("--db", db, "store file (default: a new one in a temporary directory, removed at the end)");
  CLI11_PARSE(app, argc, argv);
  fs::path dir;
  if (db.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "rheo-bench-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) return 1;
    dir = tmpl;
    db = (dir / "s.db").string();
  }
  Store store(db);
  std::vector<nlohmann::json> specs;
  for (int i = 0; i < phis; ++i)
    for (int k = 0; k < rates; ++k)
      specs.push_back({{"phi", 0.70 + 0.0001 * i}, {"rate", 1e-6 * std::pow(100.0, k / std::max(1.0, rates - 1.0))},
                       {"n", 64}, {"observables", {"flow"}}});
  const auto t0 = clk::now();
  const SubmitCounts c = store.submit("bench", specs, /*warm_start=*/true);
  const double submit_s = std::chrono::duration<double>(clk::now() - t0).count();
  std::printf("lease warm: %d jobs added (%d phi x %d rates, warm start) in %.2f s\n", c.added, phis, rates, submit_s);

  const QueuePick pick = lpt_pick(store);
  std::vector<double> wall, cpu;
  for (int k = 0; k < leases; ++k) {
    const double c0 = cpu_s();
    const auto w0 = clk::now();
    const auto l = store.lease_next("w", 30.0, [&store](const QueuedJob& q) { return warm_start::held_back(store, q); },
                                    pick);
    wall.push_back(std::chrono::duration<double>(clk::now() - w0).count());
    cpu.push_back(cpu_s() - c0);
    if (!l) break;
    store.complete(l->job_id, l->attempt, canned_result(l->spec));
  }
  std::printf("lease warm: %zu leases, lease_next wall median %.1f ms max %.1f ms, CPU median %.1f ms max %.1f ms\n",
              wall.size(), 1e3 * median(wall), 1e3 * *std::max_element(wall.begin(), wall.end()), 1e3 * median(cpu),
              1e3 * *std::max_element(cpu.begin(), cpu.end()));
  if (!dir.empty()) fs::remove_all(dir);
  return 0;
}
