// What the microstructure analysis costs (docs/performance.md
// "Analysis cost"): each group's time per sample on one N-particle sheared
// configuration, in units of one integration step of the same system.
// The configuration: a disordered packing (disordered_packing.h) handed to
// the engine (Simulation::from_configuration) and sheared for --warm steps,
// so velocities, spins, contacts and sliding flags come from the dynamics.
// Each figure is the best of --repeat (the machine is shared).
//
//   bench_analysis --n 10000 --repeat 3

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/job_spec.h"
#include "worker/bench/disordered_packing.h"
#include "worker/engine/simulation.h"
#include "worker/run/microstructure.h"

namespace {

double seconds(const std::function<void()>& f, int repeat) {
  double best = 1e300;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_analysis: cost of each microstructure group per sample, in integration steps"};
  int n = 10000, repeat = 3, warm = 2000, steps = 200;
  double phi = 0.80, rate = 1e-3;
  app.add_option("--n", n, "particles (even)");
  app.add_option("--phi", phi, "packing fraction");
  app.add_option("--rate", rate, "shear rate of the warm-up");
  app.add_option("--warm", warm, "steps sheared before measuring");
  app.add_option("--steps", steps, "integration steps timed per repeat");
  app.add_option("--repeat", repeat, "repeats (best is reported)");
  CLI11_PARSE(app, argc, argv);

  rheo::JobSpec job;
  job.n = n;
  job.phi = phi;
  job.rate = rate;
  rheo::engine::Simulation sim =
      rheo::engine::Simulation::from_configuration(job, rheo::bench::disordered_packing(n, phi, 1));
  sim.run(warm);
  const double step_s = seconds([&] { sim.run(steps); }, repeat) / steps;
  rheo::Configuration c;
  const double config_s = seconds([&] { c = sim.configuration(); }, repeat);
  std::printf("N = %d, phi = %.3f, dt = %g, %zu contacts; one step: %.3f ms\n", n, phi, sim.dt(),
              c.contacts.size(), 1e3 * step_s);
  std::printf("%-14s %12s %12s %s\n", "group", "ms/sample", "steps", "fraction of integration at analysis_strain 0.2, dt 0.05");
  auto row = [&](const std::string& name, double s) {
    const double in_steps = s / step_s;
    // Steps between samples: analysis_strain / (rate dt) = 4 / rate.
    std::printf("%-14s %12.2f %12.1f   rate 1e-4: %.2g%%  1e-3: %.2g%%  1e-2: %.2g%%\n", name.c_str(), 1e3 * s,
                in_steps, 100 * in_steps / 4e4, 100 * in_steps / 4e3, 100 * in_steps / 4e2);
  };
  row("configuration", config_s);
  double all = 0;
  for (const char* g : {"correlations", "connectivity", "loops", "snapshot"}) {
    rheo::JobSpec j = job;
    j.observables = {g};
    rheo::MicrostructureAccumulator acc(j);
    const double s = seconds([&] { acc.sample(c); }, repeat);
    all += s;
    row(g, s);
  }
  row("all four", all);
  const auto dir = std::filesystem::temp_directory_path() / "bench_analysis";
  std::filesystem::create_directories(dir);
  // Once per job, at its end: not a per-sample cost.
  const double snap_s = seconds([&] { rheo::write_snapshot(c, (dir / "snap").string()); }, 1);
  std::printf("%-14s %12.2f %12.1f   once per job (xyz, contacts, png, svg)\n", "write_snapshot", 1e3 * snap_s,
              snap_s / step_s);
  std::filesystem::remove_all(dir);
  return 0;
}
