// What the adaptive checkpoint interval costs (worker/run/checkpoint_pacing.h,
// docs/result.md "Checkpoint and resume"). The same job runs alternately
// without checkpoints and with them at the default maximum of 60 s (so, for
// a job of a few minutes, at the adaptive interval all the way), each
// checkpoint copied out as the worker process does; it prints each run's wall
// and CPU time (the CPU time is what to compare on a loaded machine), the
// number of checkpoints, their total time, and the median CPU-time ratio.
// The bits are compared too: checkpoints must not change the result.
//
//   bench_checkpoint_pacing --n 1000 --strain 10 --repeats 3

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <vector>

#include "common/result_json.h"
#include "worker/run/job_runner.h"

namespace {

struct Run {
  double wall_s = 0, cpu_s = 0, checkpoint_s = 0;
  int checkpoints = 0;
  std::string observables;
};

Run run(const rheo::JobSpec& job, bool checkpoints) {
  Run out;
  rheo::RunHooks hooks;
  rheo::Blob kept;
  if (checkpoints) {
    hooks.checkpoint_interval_s = 60.0;
    hooks.on_checkpoint = [&](const rheo::Blob& b, const rheo::Progress&) {
      const auto t0 = std::chrono::steady_clock::now();
      kept = b;  // the worker process hands a copy to its main thread
      ++out.checkpoints;
      out.checkpoint_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const rheo::Result r = rheo::run_job(job, hooks);
  out.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.observables = rheo::result_to_json(r)["observables"].dump();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cost of the adaptive checkpoint interval"};
  int n = 1000, repeats = 3;
  double strain = 10.0, phi = 0.80, rate = 1e-2;
  app.add_option("--n", n, "particles")->capture_default_str();
  app.add_option("--strain", strain, "run.strain_max (rel_error 1e-6: runs to it)")->capture_default_str();
  app.add_option("--phi", phi)->capture_default_str();
  app.add_option("--rate", rate)->capture_default_str();
  app.add_option("--repeats", repeats, "pairs of runs")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  rheo::JobSpec job;
  job.phi = phi;
  job.rate = rate;
  job.n = n;
  job.run.strain_max = strain;
  job.run.strain_transient_min = std::min(1.0, strain / 4);
  job.run.rel_error = 1e-6;
  std::vector<double> ratios;
  std::string reference;
  std::printf("pair  without: wall_s cpu_s  with: wall_s cpu_s  checkpoints  checkpoint_s  cpu ratio\n");
  for (int k = 0; k < repeats; ++k) {
    // Alternate the order so that a drift of the machine's load cancels.
    Run a, b;
    if (k % 2 == 0) {
      a = run(job, false);
      b = run(job, true);
    } else {
      b = run(job, true);
      a = run(job, false);
    }
    if (reference.empty()) reference = a.observables;
    if (a.observables != reference || b.observables != reference) {
      std::printf("results differ between runs: checkpoints changed the bits\n");
      return 1;
    }
    ratios.push_back(b.cpu_s / a.cpu_s);
    std::printf("%4d  %14.2f %5.2f  %11.2f %5.2f  %11d  %12.4f  %.4f\n", k, a.wall_s, a.cpu_s, b.wall_s, b.cpu_s,
                b.checkpoints, b.checkpoint_s, ratios.back());
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("median CPU-time ratio with/without checkpoints: %.4f (n %d, strain %g, %d pairs); results bit-identical\n",
              ratios[ratios.size() / 2], n, strain, repeats);
  return 0;
}
