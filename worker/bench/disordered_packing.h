#pragma once
// A disordered, overlapping bidisperse packing built without the engine, for
// the analysis benchmark and the analysis tests (fast vs reference on random
// networks): random positions from a seed, then steepest descent on the
// harmonic overlap energy (k_n = 1) for a fixed number of sweeps, so the
// contact network looks like a compressed packing (z ~ 4 at phi = 0.85) rather
// than an ideal gas. Velocities and spins are random normal numbers. Not a
// jammed state: the analysis only needs a realistic network.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "worker/analysis/pair_search.h"
#include "worker/geometry/configuration.h"

namespace rheo::bench {

inline Configuration disordered_packing(int n, double phi, std::uint64_t seed, double strain = 0.0,
                                        int sweeps = 200) {
  Configuration c;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double area = 0;
  for (int i = 0; i < n; ++i) {
    const double r = i % 2 == 0 ? 0.5 : 0.7;  // docs/model.md: half d = 1, half d = 1.4
    c.radius.push_back(r);
    area += M_PI * r * r;
  }
  c.L = std::sqrt(area / phi);
  c.strain = strain;
  c.rate = 1e-3;
  for (int i = 0; i < n; ++i) {
    c.x.push_back(uni(rng) * c.L);
    c.y.push_back(uni(rng) * c.L);
  }
  const LeesEdwardsBox box = LeesEdwardsBox::of(c);
  std::vector<double> fx(n), fy(n);
  for (int s = 0; s < sweeps; ++s) {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    analysis::CellGrid grid(c, 1.4);
    grid.for_each_pair_within([&](int i, int j, double dx, double dy) {
      const double d = std::sqrt(dx * dx + dy * dy), sum = c.radius[i] + c.radius[j];
      if (d >= sum || d == 0.0) return;
      const double f = (sum - d) / d;  // k_n delta along n = r_ij / |r_ij|
      fx[i] += f * dx, fy[i] += f * dy;
      fx[j] -= f * dx, fy[j] -= f * dy;
    });
    for (int i = 0; i < n; ++i) {
      c.x[i] += 0.2 * fx[i];
      c.y[i] += 0.2 * fy[i];
      box.wrap(c.x[i], c.y[i]);
    }
  }
  for (int i = 0; i < n; ++i) {
    c.ux.push_back(1e-3 * gauss(rng));
    c.uy.push_back(1e-3 * gauss(rng));
    c.omega.push_back(-0.5e-3 + 1e-3 * gauss(rng));
  }
  return c;
}

}  // namespace rheo::bench
