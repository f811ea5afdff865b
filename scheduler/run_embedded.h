#pragma once
// `rheosweep run GRID.json` / `rheosweep run --sweep NAME --phi ... --rate ...`:
// the embedded default. Submits the grid through the store (a job already
// there is not added again), starts the broker in-process on an ipc endpoint
// in a private temporary directory, spawns K `rheosweep-worker` processes,
// shows progress until every job of the sweep is final, then stops the
// workers and prints the results table.
//
// Ctrl-C (SIGINT) or SIGTERM: the workers are told to stop (SIGTERM); each
// checkpoints its job and hands it back while the broker is still up, and
// the command exits 130. Run the same command again and it resumes: the
// submit adds nothing, the handed-back jobs continue from their checkpoints.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scheduler/grid.h"

namespace rheo {

struct RunOptions {
  std::string db = "rheosweep.db";
  std::string sweep;
  std::vector<nlohmann::json> specs;  // the expanded grid (may be empty: resume the sweep)
  int workers = 0;                     // 0: one per core
  // Engine threads of each worker's job (--threads-per-job); 0: the cores
  // divided among the workers (at least 1). Same bits for every value.
  int threads_per_job = 0;
  double checkpoint_interval_s = 60.0;
  double lease_s = 30.0;
  std::string worker_binary;           // empty: next to this executable, or ../worker/
  std::optional<bool> tty;             // progress style; unset: isatty(stdout)
  // Record warm start on the sweep (docs/store.md); a sweep stored with it
  // keeps it without the flag.
  bool warm_start = false;
  bool variant = false;  // add jobs at (phi, rate) points the sweep has, with other settings
  // Queue order within the sweep (scheduler/schedule.h): lpt or rate.
  std::string order = "lpt";
};

// The rheosweep-worker to spawn: RunOptions::worker_binary, else the one next
// to /proc/self/exe, else <exe dir>/../worker/rheosweep-worker (build tree).
// Empty when none exists.
std::string find_worker_binary(const std::string& configured);

// Returns the exit code: 0 when the sweep finished (failed jobs included,
// they are in the table), 130 when interrupted, 2 on bad input, 1 when the
// workers could not run.
int run_embedded(const RunOptions& options);

// The command: expands the grid (scheduler/grid.h; a bad grid or --set is a
// one-line reason and exit 2), then run_embedded.
int run_command(const GridArgs& grid, RunOptions options);

}  // namespace rheo
