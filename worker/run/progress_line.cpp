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
  if (p.phase == Phase::done || p.particle_steps_per_s <= 0.0) return line;
  const auto seconds_to = [&](std::int64_t step) {
    return duration_text(static_cast<double>(step - p.steps) * n / p.particle_steps_per_s);
  };
  if (p.target_past_budget || p.target_steps > p.steps) {
    std::snprintf(buf, sizeof buf, "  target %.3g ", p.rel_error_target);
    line += buf;
    line += p.target_past_budget ? "past the budget" : "in ~" + seconds_to(p.target_steps);
  }
  if (p.budget_steps > p.steps) line += "  budget ends in " + seconds_to(p.budget_steps);
  return line;
}

}  // namespace rheo
