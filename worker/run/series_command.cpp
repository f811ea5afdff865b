#include "worker/run/series_command.h"

#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/job_json.h"
#include "common/runner_checkpoint.h"
#include "worker/io/series_csv.h"
#include "worker/run/command_files.h"

namespace rheo {

int series_command(const SeriesOptions& o, std::ostream& out, std::ostream& err) {
  JobSpec job;
  try {
    job = load_job_file(o.job_path, o.sets);
  } catch (const JobError& e) {
    err << e.what() << "\n";
    return 2;
  }
  if (!output_location_ok("--out", o.out_path, err)) return 2;
  Blob blob;
  if (!read_checkpoint_file(o.checkpoint_path, blob, err)) return 2;
  std::ostringstream csv;
  try {
    const RunnerCheckpoint c = decode_checkpoint(job, blob);
    io::write_series_csv(csv, c.series, o.columns);
  } catch (const std::invalid_argument& e) {  // an unknown column
    err << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {  // a checkpoint that is corrupt or of another job
    err << o.checkpoint_path << ": " << e.what() << "\n";
    return 2;
  }
  const std::string text = csv.str();
  if (o.out_path.empty()) {
    out << text;
    return 0;
  }
  std::string why;
  if (!write_file_atomically(o.out_path, text.data(), text.size(), &why)) {
    err << "--out " << o.out_path << ": cannot write (" << why << ")\n";
    return 3;
  }
  return 0;
}

}  // namespace rheo
