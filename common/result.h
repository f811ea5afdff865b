#pragma once
// The result of one job: plain data (docs/result.md, schemas/result.schema.json).
// Conversion to and from JSON lives in result_json.{h,cpp}.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/job_spec.h"

namespace rheo {

// converged: the error target met at a check of the stopping rule;
// planned_length: the run reached the length the planned rule fixed
// (run.stopping "planned"), its error whatever it came to (target_met says);
// budget_exhausted: a budget (or an interruption) ended it first;
// unstable, invalid: no physical result (reason says why).
enum class Status { converged, planned_length, budget_exhausted, unstable, invalid };

// converged, planned_length or budget_exhausted: a run that measured
// (estimates, a final state), which the scheduler keeps as done.
inline bool finished_run(Status s) {
  return s == Status::converged || s == Status::planned_length || s == Status::budget_exhausted;
}

const char* to_string(Status s);
Status status_from_string(const std::string& s);  // throws std::invalid_argument

// A steady-state scalar: mean, its autocorrelation-aware standard error, and
// the number of effectively independent samples behind it.
struct Estimate {
  double mean = 0.0;
  double stderr_ = 0.0;  // "stderr" is a macro in <cstdio>
  double n_eff = 0.0;
};

// A sampled function (correlation, histogram): bin centres, values, errors.
struct Function1D {
  std::vector<double> x, value, err;
};

struct Provenance {
  std::string version, git_commit, compiler, flags, build_type, host;
  // How the engine ran (execution settings, not part of the job): the
  // contact-kernel path (plain, baseline, avx2, avx512) and the threads of
  // the job's last stretch; empty / 0 in results of older binaries.
  std::string simd;
  int threads = 0;
};

struct Result {
  Status status = Status::invalid;
  std::string reason;             // set for unstable and invalid
  double strain = 0.0;            // total strain integrated (transient included)
  double steady_state_strain = 0.0;  // strain where measurement starts (end of transient)
  std::int64_t steps = 0;
  double wall_s = 0.0;
  double particle_steps_per_s = 0.0;
  bool target_met = false;        // rel. stderr of sigma <= job.run.rel_error (always when converged)
  // Two-sided coverage of mean +- stderr for every estimate (docs/result.md):
  // 0.6827 (that of +-1 sd of a Gaussian) from batch means with a Student-t
  // quantile; 0 when there are no estimates, or in results of older binaries.
  double stderr_confidence = 0.0;
  std::map<std::string, Estimate> observables;
  std::map<std::string, Function1D> functions;
  // Flags and small facts that are not estimates (e.g. "xi_v_box_bounded").
  std::map<std::string, std::string> notes;
  JobSpec job;  // the job as run, defaults filled in
  Provenance provenance;
};

// "" when a result's status and target_met agree: converged means the
// target was met; planned_length goes either way and belongs only to a job
// with run.stopping "planned"; budget_exhausted, unstable and invalid mean
// it was not met. Else the one-line reason, naming result.target_met or
// result.status.
std::string status_problem(Status status, bool target_met, RunParams::Stopping stopping);

// What this binary is and where it runs.
Provenance current_provenance();

}  // namespace rheo
