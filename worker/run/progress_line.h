#pragma once
// The progress line `rheosweep-worker run` prints on stderr (--progress):
//   measuring strain 0.314 / 2  steps 6280000  rel.err 0.123  7.1e+07 p-steps/s  budget ends in 1.3 h
// The last part is when the job's first budget (strain_max, steps_max or
// particle_steps_max) ends at the speed so far; the job may end sooner, on
// its error target.

#include <string>

#include "common/progress.h"

namespace rheo {

// n: the job's particle count.
std::string progress_line(const Progress& p, int n);

}  // namespace rheo
