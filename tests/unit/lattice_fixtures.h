#pragma once
// Periodic lattices for the analysis tests. Each fits the square box (a
// triangular or honeycomb lattice only approximately: rows are squeezed by
// about 1 %, which changes no contact and no bond order), and its radii are
// chosen so that nearest neighbours overlap and next-nearest ones do not, so
// the contact network can be found from overlaps.

#include <cmath>

#include "worker/geometry/configuration.h"

namespace rheo::test {

// nx x ny square lattice of spacing 1 (box nx = ny = m), sheared affinely by
// `shear` (x += shear * y) and placed in a Lees-Edwards box of that strain.
inline Configuration square_lattice(int m, double radius = 0.52, double strain = 0.0, double shear = 0.0) {
  Configuration c;
  c.L = m;
  c.strain = strain;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const double y = j + 0.5;
      double x = i + 0.5 + shear * y;
      x -= c.L * std::floor(x / c.L);
      c.x.push_back(x);
      c.y.push_back(y);
      c.radius.push_back(radius);
    }
  return c;
}

inline int square_index(int m, int i, int j) { return ((j + m) % m) * m + (i + m) % m; }

// Triangular lattice: 7 columns of spacing 1, 8 rows of spacing 7/8 (ideal
// sqrt(3)/2 = 0.866), odd rows shifted by 1/2. 56 particles, 6 contacts each.
inline Configuration triangular_lattice() {
  Configuration c;
  const int nx = 7, ny = 8;
  c.L = 7.0;
  const double hy = c.L / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      c.x.push_back(i + 0.25 + 0.5 * (j % 2));
      c.y.push_back((j + 0.5) * hy);
      c.radius.push_back(0.52);
    }
  return c;
}

// Honeycomb: 4 x 7 rectangular cells of 3 x sqrt(3) bond lengths with 4 sites
// each, y squeezed by 12 / (7 sqrt 3) = 0.99. 112 particles, 3 contacts each.
inline Configuration honeycomb_lattice() {
  Configuration c;
  const int nx = 4, ny = 7;
  c.L = 12.0;
  const double sy = c.L / (ny * std::sqrt(3.0));
  const double h = std::sqrt(3.0) / 2.0;
  const double sites[4][2] = {{0.0, 0.0}, {1.0, 0.0}, {1.5, h}, {2.5, h}};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (const auto& s : sites) {
        c.x.push_back(3.0 * i + s[0] + 0.25);
        c.y.push_back((std::sqrt(3.0) * j + s[1] + 0.25) * sy);
        c.radius.push_back(0.53);
      }
  return c;
}

}  // namespace rheo::test
