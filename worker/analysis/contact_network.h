#pragma once
// The contact network of one configuration as an undirected graph with bond
// vectors (minimum image, Lees-Edwards). Taken from Configuration::contacts
// when the engine supplied them; otherwise found from overlaps
// (R_i + R_j - |r_ij| > 0, docs/model.md "Contact forces") with a cell grid.

#include <vector>

#include "worker/geometry/configuration.h"

namespace rheo::analysis {

struct Bond {
  int i = 0, j = 0;       // i < j
  double dx = 0, dy = 0;  // r_j - r_i, minimum image: the bond from i to j
  bool sliding = false;
};

struct ContactNetwork {
  int n = 0;  // particles (vertices), including rattlers
  std::vector<Bond> bonds;
};

// Throws std::invalid_argument on a contact naming a particle out of range.
ContactNetwork contact_network(const Configuration& c);

// The same network with only the non-sliding (sticking) contacts.
ContactNetwork sticking_subnetwork(const ContactNetwork& net);

// Contacts per particle (z_i).
std::vector<int> contact_numbers(const ContactNetwork& net);

}  // namespace rheo::analysis
