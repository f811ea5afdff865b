#include "worker/analysis/configuration_check.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace rheo::analysis {

namespace {

void fail(const std::string& field, const std::string& why) {
  throw std::invalid_argument("configuration." + field + ": " + why);
}

void per_particle(const std::vector<double>& v, const char* field, std::size_t n, bool optional) {
  if (optional && v.empty()) return;
  if (v.size() != n) fail(field, std::to_string(v.size()) + " values for " + std::to_string(n) + " particles");
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) fail(field, "not finite at particle " + std::to_string(i));
}

}  // namespace

void check_configuration(const Configuration& c) {
  if (!(c.L > 0.0) || !std::isfinite(c.L)) fail("L", "must be a finite number > 0 (got " + std::to_string(c.L) + ")");
  if (!std::isfinite(c.strain)) fail("strain", "not finite");
  const std::size_t n = c.x.size();
  per_particle(c.y, "y", n, false);
  per_particle(c.x, "x", n, false);
  per_particle(c.radius, "radius", n, false);
  for (std::size_t i = 0; i < n; ++i)
    if (!(c.radius[i] > 0.0)) fail("radius", "must be > 0 (particle " + std::to_string(i) + ")");
  per_particle(c.ux, "ux", n, true);
  per_particle(c.uy, "uy", n, true);
  per_particle(c.omega, "omega", n, true);
  const long ni = static_cast<long>(n);
  for (std::size_t k = 0; k < c.contacts.size(); ++k) {
    const Contact& t = c.contacts[k];
    if (t.i < 0 || t.j < 0 || t.i >= ni || t.j >= ni || t.i == t.j)
      fail("contacts", "contact " + std::to_string(k) + " pairs (" + std::to_string(t.i) + ", " +
                           std::to_string(t.j) + "), allowed: two different particles in [0, " +
                           std::to_string(n) + ")");
  }
}

}  // namespace rheo::analysis
