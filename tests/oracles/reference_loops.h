#pragma once
// Brute-force loop counter, the oracle for worker/analysis/loops.cpp (in
// the test library rheo_oracles, not in production: exponential in the loop
// size). A different algorithm on
// purpose: enumerate every simple cycle of up to k_max particles in the
// pruned network by depth-first search, and keep those that are geometrically
// empty: the unwrapped polygon does not wrap the torus, and no other surviving
// particle and no chord between its own particles lies inside it
// (point-in-polygon). Those are exactly the faces bounded by a simple cycle.

#include <array>

#include "worker/analysis/contact_network.h"
#include "worker/geometry/configuration.h"

namespace rheo::oracles {

using analysis::Bond;
using analysis::ContactNetwork;

// counts[k] = number of empty loops of k particles, k = 3..k_max (<= 12).
std::array<int, 13> reference_loop_counts(const Configuration& c, const ContactNetwork& net, int k_max);

}  // namespace rheo::oracles
