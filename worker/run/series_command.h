#pragma once
// `rheosweep-worker series JOB CHECKPOINT [--set k=v] [--columns a,b] [--out F]`:
// the sampled scalar series held in a job's checkpoint (`run --checkpoint`),
// as CSV (worker/io/series_csv.h): every sample since the start of shear,
// transient included, so that a researcher can look at the stress signal
// itself (its bursts, how long a level lasts) and not only at its mean.
// The job file, with the same --set overrides as the run, must be the
// checkpoint's job (common/runner_checkpoint.h: the physics must match).
// Exit codes: 0 written; 2 bad input (one line on stderr: the job, the
// checkpoint, an unknown column); 3 --out could not be written.

#include <ostream>
#include <string>
#include <vector>

namespace rheo {

struct SeriesOptions {
  std::string job_path;
  std::string checkpoint_path;
  std::vector<std::string> sets;
  std::vector<std::string> columns;  // empty: all (worker/io/series_csv.h)
  std::string out_path;              // empty: stdout
};

int series_command(const SeriesOptions& o, std::ostream& out, std::ostream& err);

}  // namespace rheo
