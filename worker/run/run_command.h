#pragma once
// `rheosweep-worker run` and `rheosweep-worker validate`: one job without a
// scheduler. Exit codes (docs/result.md):
//   0  a result with status converged, planned_length or budget_exhausted
//   1  a result with status unstable or invalid (written all the same)
//   2  a bad job (the one-line reason on stderr, nothing else written)
//   3  the result or checkpoint could not be written

#include <optional>
#include <string>
#include <vector>

namespace rheo {

struct RunCommandOptions {
  std::string job_path;
  std::string out_path;               // empty: JSON to stdout (or the table)
  std::vector<std::string> sets;      // --set key=value, applied in order
  std::string format = "json";        // json | table
  std::string checkpoint_path;        // empty: no checkpoints
  double checkpoint_interval_s = 60.0;
  std::string resume_path;            // empty: fresh start
  // Where a job asking for "snapshot" writes PREFIX.xyz, .contacts.dat, .png,
  // .svg; empty: RESULT.snapshot beside --out (minus .json), else
  // ./snapshot.
  std::string snapshot_prefix;
  int threads = 1;                    // engine threads (--threads); the bits do not depend on it
  // --progress: seconds between progress lines on stderr, 0 never; unset,
  // every 5 s on a terminal (the line rewritten in place) and never when
  // stderr is redirected.
  std::optional<double> progress_interval_s;
};

int run_command(const RunCommandOptions& o);
int validate_command(const std::string& job_path, const std::vector<std::string>& sets);

}  // namespace rheo
