#pragma once
// The progress line `rheosweep-worker run` prints on stderr (--progress):
//   measuring strain 0.314 / 2  steps 6280000  rel.err 0.1234  7.1e+07 p-steps/s  strain_max in 1.3 h
// The last part is when the strain budget ends at the speed so far and the
// job's dt (a job may end sooner, on its error target or another budget).

#include <string>

#include "common/progress.h"

namespace rheo {

// particle_steps_per_strain: N / (rate dt), the work of one strain unit.
std::string progress_line(const Progress& p, double particle_steps_per_strain);

}  // namespace rheo
