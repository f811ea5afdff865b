#pragma once
// When the runner's next checkpoint is due (docs/result.md, "Checkpoint and resume").
// A worker killed at wall time t loses the work since its last checkpoint.
// The interval grows with the time this session has run, so that the loss
// stays below kLossFraction of the work done (a few percent of any job), and
// is never longer than the configured maximum (--checkpoint-interval,
// default 60 s): the loss is at most "2 % of the job or 60 s, whichever is
// less". Two floors keep checkpoints cheap: at least kCostFactor times what
// the last checkpoint took (so they cost at most 1 % of the run) and at least
// kMinIntervalS (so a scheduler does not store checkpoints of short jobs at
// a high rate). Wall-time pacing only decides when a state is saved, never
// the state: the bits of a job do not depend on it.

#include <algorithm>

namespace rheo {

inline constexpr double kCheckpointLossFraction = 0.02;
inline constexpr double kCheckpointCostFactor = 100.0;
inline constexpr double kCheckpointMinIntervalS = 0.5;

// elapsed_s: wall time of this session's shearing so far; last_cost_s: CPU
// time of the shearing thread that the previous checkpoint took (0 before the
// first: wall time would count waiting for a core on a loaded machine);
// max_interval_s: the configured maximum (> 0).
inline double checkpoint_interval(double elapsed_s, double last_cost_s, double max_interval_s) {
  const double adaptive = std::max({kCheckpointLossFraction * elapsed_s, kCheckpointCostFactor * last_cost_s,
                                    kCheckpointMinIntervalS});
  return std::min(max_interval_s, adaptive);
}

}  // namespace rheo
