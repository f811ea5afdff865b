#pragma once
// The query and bookkeeping commands of `rheosweep` (docs/cli.md): submit,
// status, results, resume, cancel, extend. Each takes plain options, prints
// to stdout, reports bad input as one line on stderr, and returns the exit
// code: 0 done, 2 bad input (nothing written), 1 the store failed.
// Every command but submit refuses a --db file that does not exist rather
// than creating an empty one.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scheduler/grid.h"

namespace rheo {

class Store;

// Checked before any work: a --db that exists must be a writable file in a
// writable directory (SQLite's WAL files go beside it); one that does not
// exist needs an existing, writable directory. Throws std::invalid_argument
// "--db PATH: ..." with the reason.
void check_db_location(const std::string& db);

// The one wording of an unknown sweep, for every command:
//   --sweep: no sweep named "X" in DB (sweeps: a, b)
// Throws StoreError with it when `store` has no such sweep.
void require_sweep(const Store& store, const std::string& sweep);

// A sweep that already has a job at some (phi, rate) of `specs` with other
// settings (another --set) is refused with JobError naming the first key
// that differs: one sweep is one set of settings; new ones need another
// sweep name, or `--variant` to keep both in this sweep on purpose (a
// finite-size check, a frictionless reference). (submit, and `run` with a grid.)
void refuse_changed_settings(const Store& store, const std::string& sweep, const std::vector<nlohmann::json>& specs);

// warm_start: record on the sweep that its jobs are warm-started (docs/store.md).
// Refuses changed settings (refuse_changed_settings) unless `variant`.
int submit_command(const std::string& db, const GridArgs& grid, bool warm_start = false, bool variant = false);

enum class OutputFormat { text, json };

struct StatusOptions {
  std::optional<std::string> sweep;
  std::size_t running_limit = 50;  // running jobs listed; the rest are counted
  OutputFormat format = OutputFormat::text;
};
// A running job whose worker has not been heard from (no heartbeat, progress
// or checkpoint) for the protocol's liveness time (common/protocol.h) is
// marked "worker silent for N s, lease expires in M s".
int status_command(const std::string& db, const StatusOptions& options);

struct ResultsOptions {
  std::optional<std::string> sweep, phi, rate, state;  // phi, rate: a value or LO:HI; state a job state name
  std::optional<std::string> columns;                   // comma list (results_format.h), or "all"
  std::string format = "table";
};
int results_command(const std::string& db, const ResultsOptions& options);

int resume_command(const std::string& db, const std::optional<std::string>& sweep, bool include_live_leases);
// A sweep's queued and running jobs, or the given job ids (or prefixes).
int cancel_command(const std::string& db, const std::optional<std::string>& sweep,
                   const std::vector<std::string>& ids = {});

struct ExtendOptions {
  std::optional<std::string> sweep;
  std::vector<std::string> ids;
  double rel_error = 0.0;
  std::optional<double> strain_max;
};
int extend_command(const std::string& db, const ExtendOptions& options);

}  // namespace rheo
