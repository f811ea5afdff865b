// Warm start against cold starts on a small real grid
// (docs/performance.md "## Warm start"). For each phi, the rates run from high
// to low; a cold job starts from a random preparation, a warm job from the
// final state of the job at the next higher rate (scheduler/warm_start.h
// picks it; the final state goes over as the extended XYZ text a worker sends
// with its result and the next job's worker reads, docs/protocol.md).
// Reported per job: strain integrated by this job (steps * rate * dt), the
// transient strain (end of the MSER transient minus the start), wall time,
// and sigma, p, z with errors; at the end the totals and whether warm and
// cold steady states agree within 3 combined stderr.
//
//   bench_warm_start --phis 0.78,0.80 --rates 1e-2,3e-3,1e-3 --n 250

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "scheduler/warm_start.h"
#include "worker/bench/bench_args.h"
#include "worker/io/xyz.h"
#include "worker/run/job_runner.h"

namespace {

using rheo::bench::parse_list;

struct Outcome {
  rheo::Result r;
  std::string final_state;  // extended XYZ, as the result message carries it
  double own_strain = 0, transient = 0, start_strain = 0;
};

Outcome run(const rheo::JobSpec& job, double start_strain, const rheo::Configuration* start = nullptr) {
  Outcome o;
  rheo::RunHooks hooks;
  hooks.on_final_state = [&](const rheo::Configuration& c) {
    std::ostringstream out;
    rheo::io::write_xyz(out, c);
    o.final_state = out.str();
  };
  o.r = rheo::run_job(job, hooks, nullptr, start);
  o.start_strain = start_strain;
  o.own_strain = static_cast<double>(o.r.steps) * job.rate * job.numerics.dt;
  o.transient = o.r.steady_state_strain - start_strain;
  return o;
}

std::string pm(const rheo::Result& r, const char* name) {
  auto it = r.observables.find(name);
  if (it == r.observables.end()) return "-";
  std::ostringstream os;
  os << std::setprecision(4) << it->second.mean << " ± " << std::setprecision(2) << it->second.stderr_;
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Warm start (chain from high to low rate) against cold starts"};
  std::string phis_text = "0.78,0.80", rates_text = "1e-2,3e-3,1e-3";
  int n = 250, seeds = 1;
  double rel_error = 0.02, strain_max = 40.0, warm_transient_min = -1.0;
  app.add_option("--phis", phis_text);
  app.add_option("--rates", rates_text, "any order; chains run high to low");
  app.add_option("--n", n);
  app.add_option("--seeds", seeds, "independent chains per phi (seeds 1..K)");
  app.add_option("--rel-error", rel_error);
  app.add_option("--strain-max", strain_max);
  app.add_option("--warm-transient-min", warm_transient_min,
                 "run.strain_transient_min of warm jobs (< 0: the job default, as cold)");
  CLI11_PARSE(app, argc, argv);
  std::vector<double> rates = parse_list(rates_text);
  std::sort(rates.rbegin(), rates.rend());

  std::cout << "| phi | seed | rate | start | status | strain run | transient | wall s | sigma | p | z |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  double cold_strain = 0, warm_strain = 0, cold_wall = 0, warm_wall = 0, cold_tr = 0, warm_tr = 0;
  int agree = 0, compared = 0;
  for (double phi : parse_list(phis_text))
  for (int seed = 1; seed <= seeds; ++seed) {
    std::vector<rheo::warm_start::StoredJob> done;  // the warm chain's finished jobs, as the store would hold them
    std::vector<std::string> states;
    for (double rate : rates) {
      rheo::JobSpec job;
      job.phi = phi;
      job.rate = rate;
      job.n = n;
      job.seed = static_cast<std::uint64_t>(seed);
      job.run.rel_error = rel_error;
      job.run.strain_max = strain_max;
      job.observables = {"flow", "contacts"};
      const Outcome cold = run(job, 0.0);

      Outcome warm;
      rheo::JobSpec ran = job;  // the spec the warm chain's job ran with
      const auto src = rheo::warm_start::pick_source(job, done);
      if (!src) {
        warm = cold;  // the top of the chain starts cold either way
      } else {
        std::istringstream in(states[*src]);
        const rheo::Configuration c = rheo::io::read_xyz(in, "final state");
        rheo::JobSpec wj = job;
        if (warm_transient_min >= 0) wj.run.strain_transient_min = warm_transient_min;
        warm = run(wj, c.strain, &c);
        ran = wj;
      }
      rheo::warm_start::StoredJob s;
      s.job_id = std::to_string(rate);
      s.job = ran;
      s.finished = true;
      s.status = warm.r.status;
      s.has_final_state = !warm.final_state.empty();
      done.push_back(s);
      states.push_back(warm.final_state);

      for (const Outcome* o : {static_cast<const Outcome*>(&cold), static_cast<const Outcome*>(&warm)}) {
        std::cout << "| " << phi << " | " << seed << " | " << rate << " | " << (o == &cold ? "cold" : (src ? "warm" : "(top: cold)"))
                  << " | " << rheo::to_string(o->r.status) << " | " << std::setprecision(3) << o->own_strain << " | "
                  << o->transient << " | " << o->r.wall_s << " | " << pm(o->r, "sigma") << " | " << pm(o->r, "p")
                  << " | " << pm(o->r, "z") << " |\n";
      }
      if (!src) continue;  // totals compare the jobs that could warm start
      cold_strain += cold.own_strain;
      warm_strain += warm.own_strain;
      cold_wall += cold.r.wall_s;
      warm_wall += warm.r.wall_s;
      cold_tr += cold.transient;
      warm_tr += warm.transient;
      for (const char* name : {"sigma", "p", "z"}) {
        if (!cold.r.observables.count(name) || !warm.r.observables.count(name)) continue;
        const auto a = cold.r.observables.at(name), b = warm.r.observables.at(name);
        ++compared;
        if (std::fabs(a.mean - b.mean) <= 3 * std::hypot(a.stderr_, b.stderr_)) ++agree;
      }
    }
  }
  std::cout << "\nJobs below the top of their chain: cold strain " << cold_strain << ", warm " << warm_strain
            << " (saved " << 100 * (1 - warm_strain / cold_strain) << " %); transient strain cold " << cold_tr
            << ", warm " << warm_tr << "; wall cold " << cold_wall << " s, warm " << warm_wall << " s (saved "
            << 100 * (1 - warm_wall / cold_wall) << " %)\n"
            << "Steady states agree within 3 combined stderr: " << agree << " of " << compared
            << " (sigma, p, z per job)\n";
  return 0;
}
