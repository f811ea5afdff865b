#pragma once
// Progress of a running job: what the runner reports through its hooks
// (worker/run/job_runner.h) and what heartbeats and checkpoints carry
// (common/messages.h), one type for both so that the worker passes it on
// unchanged. The store keeps a row of its own (scheduler/store.h
// JobProgress): the last report as stored, with the phase as its column
// text ("" before any report) and no speed.

#include <cstdint>
#include <optional>
#include <string>

namespace rheo {

enum class Phase { preparing, transient, measuring, done };

inline const char* to_string(Phase p) {
  switch (p) {
    case Phase::preparing: return "preparing";
    case Phase::transient: return "transient";
    case Phase::measuring: return "measuring";
    case Phase::done: return "done";
  }
  return "preparing";
}

// The phase a name stands for; nullopt for any other text.
inline std::optional<Phase> phase_from_string(const std::string& s) {
  for (const Phase p : {Phase::preparing, Phase::transient, Phase::measuring, Phase::done})
    if (s == to_string(p)) return p;
  return std::nullopt;
}

struct Progress {
  Phase phase = Phase::preparing;
  double strain = 0.0;         // strain done
  double strain_target = 0.0;  // job.run.strain_max
  std::int64_t steps = 0;
  std::optional<double> rel_error;  // current relative stderr of sigma; unset while unknown
  double particle_steps_per_s = 0.0;  // over this session's loop; 0 in its first second
  // The step count at which the job's first budget ends (strain_max at the
  // dt being run, steps_max or particle_steps_max); 0 while unknown. For the
  // worker's own progress line: messages do not carry it (common/messages.cpp).
  std::int64_t budget_steps = 0;
  // The error target (job.run.rel_error), and the step count at which the
  // error is predicted to reach it: the steady samples of the last
  // evaluation (a check of the stopping rule, a resume, a change of dt)
  // times (rel_error / target)^2, the 1 / sqrt(samples) law of a mean;
  // under the planned rule, once its end is fixed, that end's step.
  // target_steps is 0 while unknown (fewer batches than the rule's floor,
  // the target met) and when the budget ends first, which
  // target_past_budget says. Worker-only, like budget_steps.
  double rel_error_target = 0.0;
  std::int64_t target_steps = 0;
  bool target_past_budget = false;
};

}  // namespace rheo
