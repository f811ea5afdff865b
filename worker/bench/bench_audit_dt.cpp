// The engine's energy audit against dt (docs/accuracy.md "What the energy
// audit sees"). One packing is prepared and sheared through a transient at
// the reference dt; from that same state each dt of --dts then shears the
// same strain, and the audit (work - dissipation - change of stored energy,
// over the dissipation: Simulation::energy_imbalance, restarted by set_dt) is
// printed every 0.1 strain, with the mean shear stress of the segment.
// It tells whether a dt error of the stress shows in the power balance, the
// only signal a running job has of it.
//
//   bench_audit_dt --rate 1e-5 --seed 1 --transient 0.3 --strain 1 --dts 0.4,0.2,0.1,0.05,0.025
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/job_spec.h"
#include "worker/bench/bench_args.h"
#include "worker/engine/simulation.h"

using namespace rheo;
using namespace rheo::engine;

int main(int argc, char** argv) {
  CLI::App app{"The energy audit's imbalance against dt, from one sheared state"};
  JobSpec job;
  job.phi = 0.80;
  job.rate = 1e-5;
  job.n = 256;
  double transient = 0.3, strain = 1.0, ref_dt = 0.05;
  std::string dts_text = "0.4,0.2,0.1,0.05,0.025";
  app.add_option("--phi", job.phi, "packing fraction");
  app.add_option("--rate", job.rate, "shear rate")->check(CLI::PositiveNumber);
  app.add_option("--n", job.n, "particle count");
  app.add_option("--seed", job.seed, "preparation seed");
  app.add_option("--transient", transient, "strain sheared at the reference dt before the dts start")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--strain", strain, "strain sheared at each dt")->check(CLI::PositiveNumber);
  app.add_option("--ref-dt", ref_dt, "timestep of the transient")->check(CLI::PositiveNumber);
  app.add_option("--dts", dts_text, "timesteps compared");
  CLI11_PARSE(app, argc, argv);
  const std::vector<double> dts = bench::parse_list(dts_text);
  for (double dt : dts)
    if (!(dt > 0.0)) {
      std::fprintf(stderr, "--dts: %g is not a timestep (each must be > 0)\n", dt);
      return 2;
    }

  job.numerics.dt = ref_dt;
  Simulation sim = Simulation::prepare(job);
  sim.run(std::llround(transient / (job.rate * ref_dt)));
  const Blob start = sim.save();
  std::printf("# phi %g, rate %g, N %d, seed %llu: transient %g at dt %g, then %g strain per dt\n", job.phi,
              job.rate, job.n, static_cast<unsigned long long>(job.seed), transient, ref_dt, strain);
  std::printf(
      "# dt, audit every 0.1 strain (NaN: fewer than 20 audits so far), "
      "mean sigma = -P_xy over 10 samples per 0.1\n");
  const int blocks = static_cast<int>(std::lround(strain / 0.1));
  for (double dt : dts) {
    Simulation s = Simulation::restore(job, start);
    s.set_dt(dt);
    const std::int64_t per_sample = std::max<std::int64_t>(1, std::llround(0.01 / (job.rate * dt)));
    double sigma = 0.0;
    int samples = 0;
    std::printf("dt %.4g:", dt);
    for (int b = 0; b < blocks; ++b) {
      for (int q = 0; q < 10; ++q) {
        s.run(per_sample);
        sigma += -s.measure().pxy;
        ++samples;
      }
      std::printf(" %+.4f", s.energy_imbalance());
    }
    std::printf("  sigma %.4g\n", sigma / samples);
    std::fflush(stdout);
  }
}
