#pragma once
// What the store's files (scheduler/store_*.cpp) share: reading a job row,
// appending an event, the checks of names and ids, and whether a message
// about a lease is stale. Not for the store's callers (scheduler/store.h).

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

#include "scheduler/sqlite_db.h"
#include "scheduler/store_types.h"

namespace rheo::store_sql {

// Columns of a JobRow, in read_job_row order (jobs j JOIN sweeps s).
extern const char* const kJobColumns;
JobRow read_job_row(const Statement& q);

void add_event(Db& db, double now, const std::string& job_id, const std::string& kind, const std::string& text);

// A number as the event log writes it (12 significant digits).
std::string num(double x);

// Throws StoreError unless 1 to 200 printable characters.
void check_sweep_name(const std::string& name);
// Throws StoreError unless finite and > 0.
void check_lease_seconds(double s);

std::optional<std::int64_t> sweep_id(const Db& db, const std::string& name);
// Throws StoreError for an unknown sweep.
std::int64_t require_sweep(const Db& db, const std::string& name);

// A job id, or a unique prefix of at least 6 hex digits, to the full id;
// `what` (the command) starts the message of an unknown or ambiguous one.
std::string resolve_job_id(const Db& db, const std::string& id, const std::string& what);

// The current state and attempt of a job; none if unknown.
struct Live {
  JobState state;
  std::int64_t attempt;
};
std::optional<Live> live(const Db& db, const std::string& job_id);

// Why a message about (job, attempt) for a running lease is stale, or "" if
// it is current.
std::string staleness(const std::optional<Live>& l, const std::string& job_id, std::int64_t attempt);

bool finite_all(std::initializer_list<double> xs);

}  // namespace rheo::store_sql
