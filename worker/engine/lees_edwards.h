#pragma once
// Lees-Edwards geometry (MODEL.md "Boundary conditions"): the periodic image
// above the box is shifted in x by the offset s = frac(strain) * L. Branches
// instead of floor(): pairs and particles that cross a boundary are rare, so
// the branches are well predicted and cheaper than a libm call.

namespace rheo::engine {

struct LeesEdwardsBox {
  double L = 0.0;
  double half = 0.0;    // L / 2
  double offset = 0.0;  // s in [0, L)

  LeesEdwardsBox() = default;
  LeesEdwardsBox(double L_, double offset_) : L(L_), half(0.5 * L_), offset(offset_) {}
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

}  // namespace rheo::engine
