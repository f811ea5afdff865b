#include "worker/run/run_command.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>

#include "common/job_json.h"
#include "common/result_json.h"
#include "worker/engine/simd_path.h"
#include "worker/run/job_runner.h"
#include "worker/run/microstructure.h"
#include "worker/run/result_table.h"

namespace rheo {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

JobSpec load_job(const std::string& path, const std::vector<std::string>& sets) {
  nlohmann::json j = read_json_file(path);
  apply_overrides(j, sets);
  return job_from_json(j);
}

// Written to PATH.tmp and renamed, so a crash never leaves half a file.
bool write_atomically(const std::string& path, const char* data, std::size_t size) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out.write(data, static_cast<std::streamsize>(size))) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

int validate_command(const std::string& job_path, const std::vector<std::string>& sets) {
  try {
    load_job(job_path, sets);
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
  try {
    (void)engine::default_simd_path();  // a bad RHEO_SIMD is bad input, refused before the job runs
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  JobSpec job;
  try {
    job = load_job(o.job_path, o.sets);
  } catch (const JobError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  Blob resume;
  if (!o.resume_path.empty()) {
    std::ifstream in(o.resume_path, std::ios::binary);
    if (!in) {
      std::cerr << o.resume_path << ": cannot open checkpoint\n";
      return 2;
    }
    resume.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  // SIGINT / SIGTERM: checkpoint (if asked) and end with "interrupted".
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  RunHooks hooks;
  hooks.should_stop = [] { return g_stop.load(); };
  const int threads = o.threads;
  hooks.threads = [threads] { return threads; };
  bool checkpoint_failed = false;
  if (!o.checkpoint_path.empty()) {
    hooks.checkpoint_interval_s = o.checkpoint_every_s;
    hooks.on_checkpoint = [&](const Blob& b, const Progress&) {
      if (!write_atomically(o.checkpoint_path, reinterpret_cast<const char*>(b.data()), b.size()))
        checkpoint_failed = true;
    };
  }
  if (isatty(STDERR_FILENO)) {
    hooks.progress_interval_s = 5.0;
    hooks.on_progress = [](const Progress& p) {
      std::fprintf(stderr, "\r%-9s strain %.3f / %.3g  steps %lld  rel.err %s  %.3g p-steps/s   ", to_string(p.phase),
                   p.strain, p.strain_target, static_cast<long long>(p.steps),
                   p.rel_error < 0 ? "-" : std::to_string(p.rel_error).substr(0, 6).c_str(), p.particle_steps_per_s);
      if (p.phase == Phase::done) std::fprintf(stderr, "\n");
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
    if (!write_atomically(o.out_path, text.data(), text.size())) {
      std::cerr << o.out_path << ": cannot write result\n";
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
    std::cerr << o.checkpoint_path << ": cannot write checkpoint\n";
    return 3;
  }
  return (r.status == Status::converged || r.status == Status::budget_exhausted) ? 0 : 1;
}

}  // namespace rheo
