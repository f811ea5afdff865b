#pragma once
// The query and bookkeeping commands of `rheosweep` (docs/store.md "Commands"): submit,
// status, results, resume, cancel, extend. Each takes plain options, prints
// to stdout, reports bad input as one line on stderr, and returns the exit
// code: 0 done, 2 bad input (nothing written), 1 the store failed.
// Every command but submit refuses a --db file that does not exist rather
// than creating an empty one.

#include <optional>
#include <string>
#include <vector>

#include "scheduler/grid.h"

namespace rheo {

// warm_start: record on the sweep that its jobs are warm-started (docs/store.md).
int submit_command(const std::string& db, const GridArgs& grid, bool warm_start = false);

struct StatusOptions {
  std::optional<std::string> sweep;
  std::size_t running_limit = 50;  // running jobs listed; the rest are counted
};
int status_command(const std::string& db, const StatusOptions& options);

struct ResultsOptions {
  std::optional<std::string> sweep, phi, rate, state;  // phi, rate as numbers; state a job state name
  std::string format = "table";
};
int results_command(const std::string& db, const ResultsOptions& options);

int resume_command(const std::string& db, const std::optional<std::string>& sweep, bool include_live_leases);
int cancel_command(const std::string& db, const std::string& sweep);

struct ExtendOptions {
  std::optional<std::string> sweep;
  std::vector<std::string> ids;
  double rel_error = 0.0;
  std::optional<double> strain_max;
};
int extend_command(const std::string& db, const ExtendOptions& options);

}  // namespace rheo
