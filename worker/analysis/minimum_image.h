#pragma once
// Lees-Edwards minimum image for analysis (docs/model.md "Boundary conditions"),
// from a Configuration. The geometry itself is written once, in
// worker/engine/lees_edwards.h; this is the analysis' view of it.

#include "worker/analysis/configuration.h"
#include "worker/engine/lees_edwards.h"

namespace rheo::analysis {

struct LeesEdwardsBox : engine::LeesEdwardsBox {
  static LeesEdwardsBox of(const Configuration& c) {
    return {engine::LeesEdwardsBox::of_strain(c.L, c.strain)};
  }

  // (dx, dy) = r_a - r_b on entry, any separation; the minimum image on exit.
  void minimum_image(double& dx, double& dy) const { engine::minimum_image_any(*this, dx, dy); }

  // The same for two points already in [0, L)^2: no rounding calls, for the
  // inner loops of the pair searches.
  void minimum_image_in_box(double& dx, double& dy) const { engine::minimum_image(*this, dx, dy); }

  // Maps any point into the primary box [0, L)^2.
  void wrap(double& x, double& y) const { engine::wrap_any(*this, x, y); }
};

}  // namespace rheo::analysis
