#pragma once
// The oracle of the contact forces: an obviously correct all-pairs O(N^2)
// evaluation, written straight from docs/model.md "Contact forces" with its
// own minimum image (floor and round, no branches to get wrong) and
// histories in a map keyed by particle ids; it shares no code with the
// engine's contact law (worker/engine/contact_law.h) or its lists. The fast
// pair kernels (worker/engine/forces.cpp, every SIMD path) must agree with it
// to rounding (tests/unit/test_engine_forces.cpp).

#include <map>
#include <utility>
#include <vector>

#include "worker/engine/state.h"

namespace rheo::oracles {

using engine::State;

// The model parameters of a contact (the same fields as the engine's
// ContactParams, declared apart so that no engine code is shared).
struct ContactModel {
  double kn = 1.0, kt = 0.5, gamma_n = 0.1, mu = 1.0;
  bool friction() const { return mu > 0.0 && kt > 0.0; }
};

using HistoryMap = std::map<std::pair<int, int>, double>;  // (id a < id b) -> xi

struct ReferenceForces {
  std::vector<double> fx, fy, torque;  // contact forces only, per particle in state order
  HistoryMap histories;                // updated, nonzero entries only
  double slide_energy = 0.0;
  std::vector<std::pair<int, int>> contacts;  // id pairs (a < b) with delta > 0
  std::vector<std::pair<int, int>> sliding;   // those at the Coulomb cap after the update
};

// The minimum-image separation r_i - r_j under Lees-Edwards, by the textbook
// formula: dy -> dy - L round(dy/L), dx -> dx - s round(dy/L), then dx wrapped.
void reference_separation(double L, double strain, double xi, double yi, double xj, double yj,
                          double& dx, double& dy);

ReferenceForces reference_contact_forces(const State& s, const ContactModel& p, const HistoryMap& in,
                                         double hist_dt);

}  // namespace rheo::oracles
