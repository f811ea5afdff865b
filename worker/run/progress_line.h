#pragma once
// The progress line `rheosweep-worker run` prints on stderr (--progress):
//   measuring strain 0.314 / 2  steps 6280000  rel.err 0.123  7.1e+07 p-steps/s
//     target 0.03 in ~52 min  budget ends in 1.3 h                 (one line)
// At the speed so far: when the error is predicted to reach the job's target
// (run.rel_error; "target 0.03 past the budget" when the budget ends first),
// once the stopping rule has enough batches to say, and when the job's first
// budget (strain_max, steps_max or particle_steps_max) ends.

#include <string>

#include "common/progress.h"

namespace rheo {

// n: the job's particle count.
std::string progress_line(const Progress& p, int n);

}  // namespace rheo
