#include "worker/analysis/contact_network.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "worker/analysis/pair_search.h"
#include "worker/geometry/lees_edwards.h"

namespace rheo::analysis {

ContactNetwork contact_network(const Configuration& c) {
  ContactNetwork net;
  net.n = c.size();
  const auto box = LeesEdwardsBox::of(c);
  if (!c.contacts.empty()) {
    net.bonds.reserve(c.contacts.size());
    for (const Contact& k : c.contacts) {
      if (k.i < 0 || k.j < 0 || k.i >= net.n || k.j >= net.n || k.i == k.j)
        throw std::invalid_argument("configuration.contacts: pair (" + std::to_string(k.i) + ", " +
                                    std::to_string(k.j) + ") out of range [0, " +
                                    std::to_string(net.n) + ")");
      const int i = std::min(k.i, k.j), j = std::max(k.i, k.j);
      double dx = c.x[j] - c.x[i], dy = c.y[j] - c.y[i];
      box.minimum_image(dx, dy);
      net.bonds.push_back({i, j, dx, dy, k.sliding});
    }
    return net;
  }
  double rmax = 0.0;
  for (double r : c.radius) rmax = std::max(rmax, r);
  if (net.n < 2 || rmax <= 0.0) return net;
  CellGrid grid(c, 2.0 * rmax);
  grid.for_each_pair_within([&](int i, int j, double dx, double dy) {
    const double s = c.radius[i] + c.radius[j];
    if (dx * dx + dy * dy < s * s) net.bonds.push_back({i, j, -dx, -dy, false});
  });
  return net;
}

ContactNetwork sticking_subnetwork(const ContactNetwork& net) {
  ContactNetwork s;
  s.n = net.n;
  for (const Bond& b : net.bonds)
    if (!b.sliding) s.bonds.push_back(b);
  return s;
}

std::vector<int> contact_numbers(const ContactNetwork& net) {
  std::vector<int> z(net.n, 0);
  for (const Bond& b : net.bonds) {
    ++z[b.i];
    ++z[b.j];
  }
  return z;
}

}  // namespace rheo::analysis
