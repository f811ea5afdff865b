#pragma once
// Checks that a Configuration is analysable before any analysis indexes into
// it: one value per particle in every non-empty array, a positive box, finite
// numbers, contacts naming existing particles. Throws std::invalid_argument
// with a one-line reason naming the field, e.g.
//   "configuration.radius: 9 values for 10 particles".

#include "worker/geometry/configuration.h"

namespace rheo::analysis {

void check_configuration(const Configuration& c);

}  // namespace rheo::analysis
