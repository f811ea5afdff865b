#pragma once
// The oracle: an obviously correct all-pairs O(N^2) evaluation of the contact
// forces, written straight from docs/model.md with its own minimum image (floor and
// round, no branches to get wrong) and histories in a map keyed by particle
// ids. The fast loop (forces.cpp) must agree with it to rounding.

#include <map>
#include <utility>
#include <vector>

#include "worker/engine/contact_law.h"
#include "worker/engine/state.h"

namespace rheo::engine {

using HistoryMap = std::map<std::pair<int, int>, double>;  // (id a < id b) -> xi

struct ReferenceForces {
  std::vector<double> fx, fy, torque;  // contact forces only, per particle in state order
  HistoryMap histories;                // updated, nonzero entries only
  double slide_energy = 0.0;
  std::vector<std::pair<int, int>> contacts;  // id pairs (a < b) with delta > 0
};

// The minimum-image separation r_i - r_j under Lees-Edwards, by the textbook
// formula: dy -> dy - L round(dy/L), dx -> dx - s round(dy/L), then dx wrapped.
void reference_separation(double L, double strain, double xi, double yi, double xj, double yj,
                          double& dx, double& dy);

ReferenceForces reference_contact_forces(const State& s, const ContactParams& p, const HistoryMap& in,
                                         double hist_dt);

}  // namespace rheo::engine
