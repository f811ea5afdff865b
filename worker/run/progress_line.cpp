#include "worker/run/progress_line.h"

#include <cstdio>

#include "common/duration_text.h"

namespace rheo {

std::string progress_line(const Progress& p, int n) {
  char rel[32] = "-";
  if (p.rel_error) std::snprintf(rel, sizeof rel, "%.3g", *p.rel_error);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-9s strain %.3f / %g  steps %lld  rel.err %s  %.3g p-steps/s", to_string(p.phase),
                p.strain, p.strain_target, static_cast<long long>(p.steps), rel, p.particle_steps_per_s);
  std::string line = buf;
  const auto left = p.budget_steps - p.steps;
  if (p.phase != Phase::done && p.particle_steps_per_s > 0.0 && left > 0)
    line += "  budget ends in " + duration_text(static_cast<double>(left) * n / p.particle_steps_per_s);
  return line;
}

}  // namespace rheo
