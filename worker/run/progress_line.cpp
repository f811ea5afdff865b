#include "worker/run/progress_line.h"

#include <cstdio>

#include "common/duration_text.h"

namespace rheo {

std::string progress_line(const Progress& p, double particle_steps_per_strain) {
  char rel[32] = "-";
  if (p.rel_error) std::snprintf(rel, sizeof rel, "%.4f", *p.rel_error);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-9s strain %.3f / %.3g  steps %lld  rel.err %s  %.3g p-steps/s", to_string(p.phase),
                p.strain, p.strain_target, static_cast<long long>(p.steps), rel, p.particle_steps_per_s);
  std::string line = buf;
  const double left = p.strain_target - p.strain;
  if (p.phase != Phase::done && p.particle_steps_per_s > 0.0 && left > 0.0 && particle_steps_per_strain > 0.0)
    line += "  strain_max in " + duration_text(left * particle_steps_per_strain / p.particle_steps_per_s);
  return line;
}

}  // namespace rheo
