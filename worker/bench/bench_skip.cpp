// Skip what a job does not need (docs/performance.md): what each
// observable group, each sampling interval and each physics term costs.
//  - Observable groups and sampling intervals: run_job over a fixed number of
//    steps (the error target is never met, so every run does the same steps);
//    the cost of a group is its wall time minus that of "integrate only" on
//    the same steps (preparation cancels in the difference).
//  - Fast paths mu = 0 (no histories, no rotations) and gamma_n = 0 (no
//    dashpot): Simulation::run alone, particle-steps per second.
// Times are process CPU seconds (CLOCK_PROCESS_CPUTIME_ID), not wall: on the
// shared machine other people's load shifts wall times by tens of percent,
// CPU time much less. Each figure is the best of --repeat runs, and the
// repeats go round all variants in turn so that a load change hits them all.
//
//   bench_skip --n 1000 --steps 20000 --repeat 3

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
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

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU seconds of one run_job.
double cpu_of(const rheo::JobSpec& job, rheo::Status* status) {
  const double t0 = cpu_seconds();
  const rheo::Result r = rheo::run_job(job);
  *status = r.status;
  return cpu_seconds() - t0;
}

// Best CPU time of each job over `repeat` rounds, one run of every job per round.
std::vector<double> best_cpu(const std::vector<rheo::JobSpec>& jobs, int repeat, std::vector<rheo::Status>& st) {
  std::vector<double> best(jobs.size(), 1e300);
  st.assign(jobs.size(), rheo::Status::invalid);
  for (int k = 0; k < repeat; ++k)
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      rheo::Status s;
      best[i] = std::min(best[i], cpu_of(jobs[i], &s));
      st[i] = s;
    }
  return best;
}

// Particle-steps per second of the bare integrator, preparation excluded.
double engine_speed(const rheo::JobSpec& job, std::int64_t steps, int repeat) {
  double best = 0;
  rheo::engine::Simulation sim = rheo::engine::Simulation::prepare(job);
  sim.run(steps / 10);  // out of the prepared state, lists settled
  for (int k = 0; k < repeat; ++k) {
    const double t0 = cpu_seconds();
    sim.run(steps);
    const double s = cpu_seconds() - t0;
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
            << " (CPU seconds)\n\n## Observable groups (default sample_strain 0.01, analysis_strain 0.2)\n\n"
            << "| observables | CPU s | cost over integrate-only | per sample |\n|---|---|---|---|\n";
  std::vector<std::vector<std::string>> sets = {{},           {"flow"},       {"contacts"},
                                                {"dissipation"}, {"velocities"}, {"flow", "contacts", "dissipation", "velocities"}};
  if (micro)
    for (const char* g : {"correlations", "connectivity", "loops"}) sets.push_back({g});
  std::vector<rheo::JobSpec> jobs;
  for (const auto& set : sets) {
    rheo::JobSpec j = base(n, steps);
    j.observables = set;
    jobs.push_back(j);
  }
  // Sampling intervals of the default set.
  const std::vector<double> intervals = {0.001, 0.01, 0.1};
  for (double ss : intervals) {
    rheo::JobSpec j = base(n, steps);
    j.observables = {"flow", "contacts", "dissipation", "velocities"};
    j.run.sample_strain = ss;
    jobs.push_back(j);
  }
  std::vector<rheo::Status> st;
  const std::vector<double> cpu = best_cpu(jobs, repeat, st);
  const double w0 = cpu[0];
  const double strain = steps * jobs[0].numerics.dt * jobs[0].rate;
  std::cout << "| (none: integrate only) | " << w0 << " | - | - |\n";
  for (std::size_t k = 1; k < sets.size(); ++k) {
    const auto& set = sets[k];
    std::string name;
    for (const auto& g : set) name += (name.empty() ? "" : ",") + g;
    const bool is_micro = set.size() == 1 && (set[0] == "correlations" || set[0] == "connectivity" || set[0] == "loops");
    const double samples = strain / (is_micro ? jobs[k].run.analysis_strain : jobs[k].run.sample_strain);
    std::cout << "| " << name << " | " << cpu[k] << " | " << std::showpos << 100 * (cpu[k] - w0) / w0 << std::noshowpos
              << " % | " << (samples >= 1 ? (cpu[k] - w0) / samples * 1e3 : 0.0) << " ms (" << samples << " samples)"
              << (st[k] == rheo::Status::invalid ? " INVALID" : "") << " |\n";
  }
  std::cout << "\n## Sampling interval (flow, contacts, dissipation, velocities)\n\n"
            << "| sample_strain | samples | CPU s | cost over integrate-only |\n|---|---|---|---|\n";
  for (std::size_t m = 0; m < intervals.size(); ++m) {
    const std::size_t k = sets.size() + m;
    std::cout << "| " << intervals[m] << " | " << strain / intervals[m] << " | " << cpu[k] << " | " << std::showpos
              << 100 * (cpu[k] - w0) / w0 << std::noshowpos << " % |\n";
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
