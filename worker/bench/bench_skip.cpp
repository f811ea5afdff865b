// Skip what a job does not need (issue 6, docs/performance.md): what each
// observable group, each sampling interval and each physics term costs.
//  - Observable groups and sampling intervals: run_job over a fixed number of
//    steps (the error target is never met, so every run does the same steps);
//    the cost of a group is its wall time minus that of "integrate only" on
//    the same steps (preparation cancels in the difference).
//  - Fast paths mu = 0 (no histories, no rotations) and gamma_n = 0 (no
//    dashpot): Simulation::run alone, particle-steps per second.
// Each figure is the best of --repeat runs (the machine is shared).
//
//   bench_skip --n 1000 --steps 20000 --repeat 3

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "common/job_spec.h"
#include "worker/engine/simulation.h"
#include "worker/run/job_runner.h"

namespace {

rheo::JobSpec base(int n, std::int64_t steps) {
  rheo::JobSpec j;
  j.phi = 0.80;
  j.rate = 1e-3;
  j.n = n;
  j.run.steps_max = steps;
  j.run.strain_max = 1e6;
  j.run.rel_error = 1e-9;
  j.run.strain_transient_min = 0.0;
  return j;
}

double best_wall(const rheo::JobSpec& job, int repeat, rheo::Status* status) {
  double best = 1e300;
  for (int k = 0; k < repeat; ++k) {
    const rheo::Result r = rheo::run_job(job);
    *status = r.status;
    best = std::min(best, r.wall_s);
  }
  return best;
}

// Particle-steps per second of the bare integrator, preparation excluded.
double engine_speed(const rheo::JobSpec& job, std::int64_t steps, int repeat) {
  double best = 0;
  rheo::engine::Simulation sim = rheo::engine::Simulation::prepare(job);
  sim.run(steps / 10);  // out of the prepared state, lists settled
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, static_cast<double>(steps) * job.n / s);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Cost of observable groups, sampling intervals and physics fast paths"};
  int n = 1000;
  std::int64_t steps = 20000;
  int repeat = 3;
  bool micro = true;
  app.add_option("--n", n, "particles");
  app.add_option("--steps", steps, "steps per run (rate 1e-3, dt 0.05: 1000 steps = strain 0.05)");
  app.add_option("--repeat", repeat, "runs per figure; the best is kept");
  app.add_option("--micro", micro, "also time the microstructure groups");
  CLI11_PARSE(app, argc, argv);

  std::cout << "N = " << n << ", phi 0.80, rate 1e-3, dt 0.05, " << steps << " steps per run, best of " << repeat
            << "\n\n## Observable groups (default sample_strain 0.01, analysis_strain 0.2)\n\n"
            << "| observables | wall s | cost over integrate-only | per sample |\n|---|---|---|---|\n";
  rheo::Status st;
  rheo::JobSpec none = base(n, steps);
  none.observables = {};
  const double w0 = best_wall(none, repeat, &st);
  const double strain = steps * none.numerics.dt * none.rate;
  std::cout << "| (none: integrate only) | " << w0 << " | - | - |\n";
  std::vector<std::vector<std::string>> sets = {{"flow"}, {"contacts"}, {"dissipation"}, {"velocities"},
                                                {"flow", "contacts", "dissipation", "velocities"}};
  if (micro)
    for (const char* g : {"correlations", "connectivity", "loops"}) sets.push_back({g});
  for (const auto& set : sets) {
    rheo::JobSpec j = base(n, steps);
    j.observables = set;
    const double w = best_wall(j, repeat, &st);
    std::string name;
    for (const auto& g : set) name += (name.empty() ? "" : ",") + g;
    const bool is_micro = set.size() == 1 && (set[0] == "correlations" || set[0] == "connectivity" || set[0] == "loops");
    const double samples = strain / (is_micro ? j.run.analysis_strain : j.run.sample_strain);
    std::cout << "| " << name << " | " << w << " | " << std::showpos << 100 * (w - w0) / w0 << std::noshowpos
              << " % | " << (samples >= 1 ? (w - w0) / samples * 1e3 : 0.0) << " ms (" << samples << " samples)"
              << (st == rheo::Status::invalid ? " INVALID" : "") << " |\n";
  }

  std::cout << "\n## Sampling interval (flow, contacts, dissipation, velocities)\n\n"
            << "| sample_strain | samples | wall s | cost over integrate-only |\n|---|---|---|---|\n";
  for (double ss : {0.001, 0.01, 0.1}) {
    rheo::JobSpec j = base(n, steps);
    j.observables = {"flow", "contacts", "dissipation", "velocities"};
    j.run.sample_strain = ss;
    const double w = best_wall(j, repeat, &st);
    std::cout << "| " << ss << " | " << strain / ss << " | " << w << " | " << std::showpos << 100 * (w - w0) / w0
              << std::noshowpos << " % |\n";
  }

  std::cout << "\n## Physics fast paths (Simulation::run, particle-steps/s)\n\n"
            << "| model | particle-steps/s | vs default |\n|---|---|---|\n";
  struct Variant {
    const char* name;
    double mu, gamma_n;
  };
  double ref = 0;
  for (const Variant v : {Variant{"mu 1, gamma_n 0.1 (default)", 1.0, 0.1}, Variant{"mu 0 (frictionless)", 0.0, 0.1},
                          Variant{"gamma_n 0 (no dashpot)", 1.0, 0.0}, Variant{"mu 0, gamma_n 0", 0.0, 0.0}}) {
    rheo::JobSpec j = base(n, steps);
    j.model.mu = v.mu;
    j.model.gamma_n = v.gamma_n;
    const double s = engine_speed(j, steps, repeat);
    if (ref == 0) ref = s;
    std::cout << "| " << v.name << " | " << std::setprecision(3) << s << " | " << std::showpos
              << 100 * (s - ref) / ref << std::noshowpos << " % |\n";
  }
  return 0;
}
