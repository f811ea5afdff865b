#include "worker/run/run_command.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/job_json.h"
#include "common/result_json.h"
#include "worker/engine/simd_path.h"
#include "worker/run/command_files.h"
#include "worker/run/job_runner.h"
#include "worker/run/microstructure.h"
#include "worker/run/progress_line.h"
#include "worker/run/result_table.h"

namespace rheo {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

bool write_atomically(const std::string& path, const void* data, std::size_t size, std::string* why = nullptr) {
  return write_file_atomically(path, data, size, why);
}

// Checkpoints guard against a kill, not a power loss, and come every few
// seconds: no fsync, whose cost would stretch their interval
// (checkpoint_pacing.h counts what a checkpoint costs).
bool write_checkpoint(const std::string& path, const Blob& b, std::string* why) {
  return write_file_atomically(path, b.data(), b.size(), why, /*durable=*/false);
}

// The result could not go where it was asked for: it goes to a spool file
// in $TMPDIR (or /tmp), else to stdout, and stderr says where.
void keep_result(const std::string& out_path, const std::string& why, const std::string& text) {
  const char* tmpdir = std::getenv("TMPDIR");
  const fs::path spool = fs::path(tmpdir && *tmpdir ? tmpdir : "/tmp") /
                         ("rheosweep-result-" + std::to_string(::getpid()) + ".json");
  std::string spool_why;
  if (write_atomically(spool.string(), text.data(), text.size(), &spool_why)) {
    std::cerr << "--out " << out_path << ": cannot write result (" << why << "); the result is in " << spool.string()
              << "\n";
    return;
  }
  std::cout << text;
  std::cout.flush();
  std::cerr << "--out " << out_path << ": cannot write result (" << why << "), nor " << spool.string() << " ("
            << spool_why << "); the result JSON is on stdout\n";
}

}  // namespace

int validate_command(const std::string& job_path, const std::vector<std::string>& sets) {
  try {
    load_job_file(job_path, sets);
  } catch (const JobError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}

int run_command(const RunCommandOptions& o) {
  if (o.format != "json" && o.format != "table") {
    std::cerr << "--format: must be json or table (got " << o.format << ")\n";
    return 2;
  }
  if (o.progress_interval_s && !(*o.progress_interval_s == 0.0 ||
                                 (*o.progress_interval_s >= 0.1 && *o.progress_interval_s <= 1e9))) {
    std::cerr << "--progress: must be 0 (never) or 0.1 .. 1e9 seconds (got " << *o.progress_interval_s << ")\n";
    return 2;
  }
  try {
    (void)engine::default_simd_path();  // a bad RHEO_SIMD is bad input, refused before the job runs
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  JobSpec job;
  try {
    job = load_job_file(o.job_path, o.sets);
  } catch (const JobError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  // Where the outputs go is checked before the job starts, not after it ran.
  if (!output_location_ok("--out", o.out_path, std::cerr) ||
      !output_location_ok("--checkpoint", o.checkpoint_path, std::cerr) ||
      !output_location_ok("--snapshot", o.snapshot_prefix, std::cerr))
    return 2;
  Blob resume;
  if (!o.resume_path.empty() && !read_checkpoint_file(o.resume_path, resume, std::cerr)) return 2;

  // SIGINT / SIGTERM: checkpoint (if asked) and end with "interrupted".
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  RunHooks hooks;
  hooks.should_stop = [] { return g_stop.load(); };
  const int threads = o.threads;
  hooks.threads = [threads] { return threads; };
  bool checkpoint_failed = false;
  std::string checkpoint_error;
  if (!o.checkpoint_path.empty()) {
    hooks.checkpoint_interval_s = o.checkpoint_interval_s;
    hooks.on_checkpoint = [&](const Blob& b, const Progress&) {
      if (!write_checkpoint(o.checkpoint_path, b, &checkpoint_error)) checkpoint_failed = true;
    };
  }
  const bool tty = isatty(STDERR_FILENO);
  const double progress_every = o.progress_interval_s.value_or(tty ? 5.0 : 0.0);
  if (progress_every > 0.0) {
    hooks.progress_interval_s = progress_every;
    hooks.on_progress = [tty, n = job.n](const Progress& p) {
      const std::string line = progress_line(p, n);
      if (tty) {
        std::fprintf(stderr, "\r%s\033[K", line.c_str());  // the rest of a longer line before it erased
        if (p.phase == Phase::done) std::fprintf(stderr, "\n");
      } else {
        std::fprintf(stderr, "%s\n", line.c_str());
      }
    };
  }

  std::string snapshot_prefix = o.snapshot_prefix;
  if (snapshot_prefix.empty()) {
    snapshot_prefix = o.out_path.empty() ? "snapshot" : o.out_path;
    if (snapshot_prefix.size() > 5 && snapshot_prefix.compare(snapshot_prefix.size() - 5, 5, ".json") == 0)
      snapshot_prefix.resize(snapshot_prefix.size() - 5);
    if (!o.out_path.empty()) snapshot_prefix += ".snapshot";
  }
  std::string snapshot_error;
  hooks.on_snapshot = [&](const Configuration& c) {
    try {
      write_snapshot(c, snapshot_prefix);
    } catch (const std::exception& e) {
      snapshot_error = e.what();
    }
  };

  const Result r = run_job(job, hooks, o.resume_path.empty() ? nullptr : &resume);
  const std::string text = result_to_json(r).dump(2) + "\n";
  if (!o.out_path.empty()) {
    std::string why;
    if (!write_atomically(o.out_path, text.data(), text.size(), &why)) {
      keep_result(o.out_path, why, text);
      return 3;
    }
  }
  if (o.format == "table")
    write_result_table(std::cout, r);
  else if (o.out_path.empty())
    std::cout << text;
  std::cout.flush();
  if (!snapshot_error.empty()) {
    std::cerr << snapshot_error << "\n";
    return 3;
  }
  if (checkpoint_failed) {
    std::cerr << "--checkpoint " << o.checkpoint_path << ": cannot write checkpoint (" << checkpoint_error << ")\n";
    return 3;
  }
  return finished_run(r.status) ? 0 : 1;
}

}  // namespace rheo
