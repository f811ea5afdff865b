#pragma once
// The human-readable form of a result (`rheosweep-worker run --format table`):
// the job in one line, how the run ended, and every observable as
// mean ± stderr with its n_eff, in the order of docs/result.md.

#include <ostream>

#include "common/result.h"

namespace rheo {

void write_result_table(std::ostream& out, const Result& r);

}  // namespace rheo
