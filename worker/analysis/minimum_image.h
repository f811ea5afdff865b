#pragma once
// Lees-Edwards minimum image for analysis (MODEL.md "Boundary conditions").
// The image above the box is shifted in x by offset = frac(strain) * L, so a
// pair whose y separation wraps by n boxes has its x separation shifted by
// n * offset before the ordinary periodic wrap in x.

#include <cmath>

#include "worker/analysis/configuration.h"

namespace rheo::analysis {

struct LeesEdwardsBox {
  double L = 0.0;
  double offset = 0.0;  // in [0, L)

  static LeesEdwardsBox of(const Configuration& c) {
    // Strain accumulated, not the offset (MODEL.md): reduce it only here.
    const double frac = c.strain - std::floor(c.strain);
    return {c.L, frac * c.L};
  }

  // (dx, dy) = r_a - r_b on entry; the minimum image on exit.
  void minimum_image(double& dx, double& dy) const {
    const double ny = std::round(dy / L);
    dy -= ny * L;
    dx -= ny * offset;
    dx -= L * std::round(dx / L);
  }

  // The same for two points already in [0, L)^2 (so |dx|, |dy| < L): no
  // rounding calls, for the inner loops of the pair searches.
  void minimum_image_in_box(double& dx, double& dy) const {
    const double h = 0.5 * L;
    if (dy > h) dy -= L, dx -= offset;
    else if (dy < -h) dy += L, dx += offset;
    if (dx > h) dx -= L;
    if (dx > h) dx -= L;
    if (dx < -h) dx += L;
    if (dx < -h) dx += L;
  }

  // Maps a point into the primary box [0, L)^2, carrying the x shift when y
  // wraps (a particle leaving through the top re-enters shifted by -offset).
  void wrap(double& x, double& y) const {
    const double ny = std::floor(y / L);
    y -= ny * L;
    x -= ny * offset;
    x -= L * std::floor(x / L);
    if (x >= L) x = 0.0;  // -1e-17 wraps to L in floating point
    if (y >= L) y = 0.0;
  }
};

}  // namespace rheo::analysis
