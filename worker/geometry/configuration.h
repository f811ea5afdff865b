#pragma once
// One configuration as the analysis sees it: geometry, kinematics and the
// contact network at one instant. Plain data with no behaviour, so analysis
// code (loops, correlations, connectivity, snapshots) never reaches into the
// engine's internals, and can run on configurations read from other codes.

#include <cstdint>
#include <vector>

namespace rheo {

struct Contact {
  int i = 0, j = 0;     // i < j
  double fn = 0.0;      // normal force magnitude (positive: repulsive)
  double ft = 0.0;      // tangential force on i along t = (-n_y, n_x)
  bool sliding = false; // at the Coulomb cap this step
};

struct Configuration {
  double L = 0.0;       // square box side
  double strain = 0.0;  // accumulated Lees-Edwards strain (offset = strain * L mod L)
  double rate = 0.0;    // imposed shear rate (for the affine flow)
  std::vector<double> x, y, radius;    // positions in [0, L)
  std::vector<double> ux, uy, omega;   // peculiar velocities, spins (may be empty)
  std::vector<Contact> contacts;       // may be empty; analysis then finds overlaps

  int size() const { return static_cast<int>(x.size()); }
};

}  // namespace rheo
