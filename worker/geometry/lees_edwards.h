#pragma once
// Lees-Edwards geometry (docs/model.md "Boundary conditions"): the periodic image
// above the box is shifted in x by the offset s = frac(strain) * L. Branches
// instead of floor(): pairs and particles that cross a boundary are rare, so
// the branches are well predicted and cheaper than a libm call. The general
// forms at the end take any separation or position (configurations read from
// other codes). This file is the one place the geometry is written down: the
// engine uses the free functions on its own state, the analysis the members
// on a Configuration (LeesEdwardsBox::of).

#include <cmath>

#include "worker/geometry/configuration.h"

namespace rheo {

struct LeesEdwardsBox {
  double L = 0.0;
  double half = 0.0;    // L / 2
  double offset = 0.0;  // s in [0, L)

  LeesEdwardsBox() = default;
  LeesEdwardsBox(double L_, double offset_) : L(L_), half(0.5 * L_), offset(offset_) {}

  // The strain is accumulated (docs/model.md); it is reduced to the offset only here.
  static LeesEdwardsBox of_strain(double L_, double strain) {
    return {L_, (strain - std::floor(strain)) * L_};
  }
  static LeesEdwardsBox of(const Configuration& c) { return of_strain(c.L, c.strain); }

  // The analysis' forms (below, after the free functions they call):
  // (dx, dy) = r_a - r_b on entry, any separation; the minimum image on exit.
  void minimum_image(double& dx, double& dy) const;
  // The same for two points already in [0, L)^2: no rounding calls, for the
  // inner loops of the pair searches.
  void minimum_image_in_box(double& dx, double& dy) const;
  // Maps any point into the primary box [0, L)^2.
  void wrap(double& x, double& y) const;
};

// Turns the raw difference (dx, dy) = r_i - r_j of two particles inside the
// box into the minimum image: a pair across the y boundary sees j's image
// shifted by the offset (dx -= s * round(dy / L)), then dx is wrapped.
inline void minimum_image(const LeesEdwardsBox& b, double& dx, double& dy) {
  if (dy > b.half) {
    dy -= b.L;
    dx -= b.offset;
  } else if (dy < -b.half) {
    dy += b.L;
    dx += b.offset;
  }
  // dx is now in (-2L, 2L).
  if (dx > b.half) {
    dx -= b.L;
    if (dx > b.half) dx -= b.L;
  } else if (dx < -b.half) {
    dx += b.L;
    if (dx < -b.half) dx += b.L;
  }
}

// Puts a particle that left the box back in. Crossing the top (bottom) edge
// re-enters at the bottom (top) with x shifted by -s (+s); the peculiar
// velocity needs no change, which is why the state stores peculiar velocities.
inline void wrap_into_box(const LeesEdwardsBox& b, double& x, double& y) {
  if (y >= b.L) {
    y -= b.L;
    x -= b.offset;
  } else if (y < 0.0) {
    y += b.L;
    x += b.offset;
    if (y >= b.L) y = 0.0;  // y was -tiny and rounded to L: keep it at the bottom
  }
  if (x >= b.L) {
    x -= b.L;
    if (x >= b.L) x -= b.L;
  } else if (x < 0.0) {
    x += b.L;
    if (x < 0.0) x += b.L;
    if (x >= b.L) x = 0.0;
  }
}

// General minimum image: (dx, dy) any separation; a y separation that wraps
// by n boxes shifts x by n * offset before the periodic wrap in x.
inline void minimum_image_any(const LeesEdwardsBox& b, double& dx, double& dy) {
  const double ny = std::round(dy / b.L);
  dy -= ny * b.L;
  dx -= ny * b.offset;
  dx -= b.L * std::round(dx / b.L);
}

// General wrap of any point into [0, L)^2, carrying the x shift when y wraps.
inline void wrap_any(const LeesEdwardsBox& b, double& x, double& y) {
  const double ny = std::floor(y / b.L);
  y -= ny * b.L;
  x -= ny * b.offset;
  x -= b.L * std::floor(x / b.L);
  if (x >= b.L) x = 0.0;  // -1e-17 wraps to L in floating point
  if (y >= b.L) y = 0.0;
}

inline void LeesEdwardsBox::minimum_image(double& dx, double& dy) const { minimum_image_any(*this, dx, dy); }
inline void LeesEdwardsBox::minimum_image_in_box(double& dx, double& dy) const { rheo::minimum_image(*this, dx, dy); }
inline void LeesEdwardsBox::wrap(double& x, double& y) const { wrap_any(*this, x, y); }

}  // namespace rheo
