// Engine speed in particle-steps per second (docs/performance.md;
// docs/performance.md "Engine speed"). For each N: prepare a packing at
// phi = 0.80 (FIRE), shear it at rate 1e-4 with dt = 0.05, mu = 1 (the
// paper's model, drag and all) for a warm-up, then time `--steps` steps
// `--repeats` times and print the median, once with no measurement and once
// with measure() every 0.01 strain (2000 steps at these settings).
// Two clocks: wall time, and particle-steps per second of the process's CPU
// time (CLOCK_PROCESS_CPUTIME_ID, all threads, spinning at barriers
// included), which stays meaningful when other processes share the cores (the wall figure is the one to quote only when
// the machine is otherwise idle). `--threads 1 2` times each thread count on
// the same packing; the kernel path is RHEO_SIMD's or the widest the CPU has
// (printed, with the engine's heap bytes per particle).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>
#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/job_spec.h"
#include "worker/engine/pair_kernel.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/engine/skin_rule.h"

using namespace rheo;
using namespace rheo::engine;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Of the list's runs of W consecutive pairs (the vectors of the kernel of
// width W: 4 for AVX2, 8 for AVX-512): the share whose owners lie within W
// particles and the share whose partners lie in two windows of W
// (pair_kernel_simd.inc loads those instead of gathering), with the
// kernel's guards at the arrays' ends. The runs are counted from the list's
// start, the kernel's from each force chunk's first pair, so the shares are
// those of the kernel's vectors to within the few vectors per chunk.
struct VectorWindows {
  double owners = 0.0, partners = 0.0;
};
VectorWindows vector_windows(const NeighborList& nl, int W) {
  long vectors = 0, owners = 0, partners = 0;
  const int n = static_cast<int>(nl.start.size()) - 1;
  for (std::size_t k = 0; k + W <= nl.partner.size(); k += W) {
    ++vectors;
    if (nl.owner[k + W - 1] - nl.owner[k] < W && nl.owner[k] + W <= n) ++owners;
    if (partner_windows_of(nl.partner.data() + k, W, n).lo >= 0) ++partners;
  }
  if (vectors == 0) return {};
  return {static_cast<double>(owners) / vectors, static_cast<double>(partners) / vectors};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// The prepared packing as a LAMMPS data file (atom_style sphere: id type
// diameter density x y z; 2D density is per area), so worker/bench/lammps/
// in.shear shears the same system.
void write_lammps_data(const std::string& path, const Simulation& sim) {
  const Configuration c = sim.configuration();
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "rheosweep packing N=%d L=%.17g\n\n%d atoms\n1 atom types\n\n", c.size(), c.L, c.size());
  std::fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.5 0.5 zlo zhi\n0 0 0 xy xz yz\n\nAtoms # sphere\n\n", c.L, c.L);
  for (int i = 0; i < c.size(); ++i)
    std::fprintf(f, "%d 1 %.17g 1 %.17g %.17g 0\n", i + 1, 2 * c.radius[i], c.x[i], c.y[i]);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rheosweep engine benchmark: particle-steps per second"};
  std::vector<int> sizes = {2500, 10000};
  std::vector<int> thread_counts = {1};
  int repeats = 5, steps = 4000, warmup = 4000;
  double phi = 0.80, rate = 1e-4, dt = 0.05, mu = 1.0, sample_strain = 0.01, skin = 0.0;
  int sort_interval = Numerics{}.sort_interval;
  app.add_option("--n", sizes, "particle counts")->capture_default_str();
  app.add_option("--threads", thread_counts, "thread counts, each timed on the same packing")->capture_default_str();
  app.add_option("--repeats", repeats, "timed repeats per case (median reported)")->capture_default_str();
  app.add_option("--steps", steps, "steps per timed repeat")->capture_default_str();
  app.add_option("--warmup", warmup, "steps before timing")->capture_default_str();
  app.add_option("--phi", phi)->capture_default_str();
  app.add_option("--rate", rate)->capture_default_str();
  app.add_option("--dt", dt)->capture_default_str();
  app.add_option("--mu", mu)->capture_default_str();
  app.add_option("--skin", skin, "Verlet skin (0: the job default, \"auto\")")->capture_default_str();
  app.add_option("--sort-interval", sort_interval, "spatial sort every this many list builds")->capture_default_str();
  std::string lammps_prefix;
  app.add_option("--write-lammps-data", lammps_prefix,
                 "also write each prepared packing to PREFIX<N>.data for worker/bench/lammps/in.shear");
  CLI11_PARSE(app, argc, argv);

  std::printf("%8s %7s %8s %12s %19s %12s %8s %6s %7s\n", "N", "threads", "measure", "wall ps/s", "wall min..max",
              "cpu ps/cpu-s", "pairs/N", "z", "builds");
  for (int n : sizes) {
    JobSpec job;
    job.n = n;
    job.phi = phi;
    job.rate = rate;
    job.model.mu = mu;
    job.numerics.dt = dt;
    if (skin > 0.0) job.numerics.skin = skin;
    job.numerics.sort_interval = sort_interval;
    const auto t_prep = std::chrono::steady_clock::now();
    Simulation sim = Simulation::prepare(job);
    const double prep_s = seconds_since(t_prep);
    if (!lammps_prefix.empty()) write_lammps_data(lammps_prefix + std::to_string(n) + ".data", sim);
    sim.run(warmup);
    const int measure_every = static_cast<int>(sample_strain / (rate * dt) + 0.5);
    for (int threads : thread_counts)
    for (bool with_measure : {false, true}) {
      sim.set_threads(threads);
      std::vector<double> rates, cpu_rates;
      const auto builds0 = sim.internals().nl.builds();
      double sink = 0.0;
      for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = process_cpu_s();
        // As the runner does: run() up to the next measurement.
        for (std::int64_t left = steps; left > 0;) {
          const std::int64_t to_next = with_measure ? measure_every - sim.steps() % measure_every : left;
          const std::int64_t k = std::min(left, to_next);
          sim.run(k);
          left -= k;
          if (with_measure && sim.steps() % measure_every == 0) sink += sim.measure().pxy;
        }
        rates.push_back(static_cast<double>(n) * steps / seconds_since(t0));
        cpu_rates.push_back(static_cast<double>(n) * steps / (process_cpu_s() - c0));
      }
      const auto m = sim.measure();
      std::printf("%8d %7d %8s %12.3e %9.2e..%8.2e %12.3e %8.2f %6.2f %7lld%s\n", n, threads, with_measure ? "0.01" : "off",
                  median(rates), *std::min_element(rates.begin(), rates.end()),
                  *std::max_element(rates.begin(), rates.end()), median(cpu_rates),
                  static_cast<double>(sim.internals().nl.pairs()) / n, 2.0 * m.n_contacts / n,
                  static_cast<long long>(sim.internals().nl.builds() - builds0), sink == 12345.0 ? "!" : "");
    }
    std::printf("# N=%d: preparation (FIRE) %.2f s, Verlet skin %.4g, kernel path %s, engine heap %.0f bytes/particle\n",
                n, prep_s, verlet_skin(job), to_string(sim.simd_path()),
                static_cast<double>(sim.memory_bytes()) / n);
    for (int W : {4, 8}) {
      const VectorWindows vw = vector_windows(sim.internals().nl, W);
      std::printf("# N=%d: vectors of %d pairs with owners within %d particles %.1f %%, partners in two windows of %d %.1f %%\n",
                  n, W, W, 100.0 * vw.owners, W, 100.0 * vw.partners);
    }
  }
  return 0;
}
