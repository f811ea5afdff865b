#pragma once
// `rheosweep results` output: a table for people, CSV for spreadsheets and
// pandas, JSON for programs. All three carry the same columns (docs/cli.md,
// docs/result.md), in this order:
//   job_id sweep phi rate state attempt status reason strain
//   steady_state_strain steps wall_s particle_steps_per_s target_met n seed mu dt
//                              (dt: numerics.dt of the result's job, the dt
//                              it ran at; the stored spec's before a result)
//   NAME NAME_err NAME_n_eff   for every observable: the headline ones
//                              (sqlite_schema.h headline_observables()) always,
//                              then every other one some job measured, by name
//   provenance.KEY             every provenance key some result has
//                              (version first, then by name)
// A job without a result, or without that observable, has null (JSON), an
// empty field (CSV) or "-" (table). The table writes NAME and NAME_err as one
// "mean ± err" cell, leaves out columns no row has, and puts the reason last
// as "note". --columns selects and orders columns by these names.
//
// Filters (--phi, --rate) match a value as the table prints it: within a
// relative 5e-4 (half a unit of the 4th significant digit), or a range
// LO:HI, both ends included with the same tolerance.

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scheduler/store.h"

namespace rheo {

enum class ResultsFormat { table, csv, json };

// Throws std::invalid_argument("--format: must be table, csv or json (got X)").
ResultsFormat results_format_from_string(const std::string& s);

// Named columns and one row of values per job (null: no value).
struct ResultsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<nlohmann::json>> rows;
  std::optional<std::size_t> column(const std::string& name) const;
};

ResultsTable results_table(const std::vector<ResultRow>& rows);

// "phi,rate,sigma" keeps those columns in that order ("all": every column).
// Throws std::invalid_argument naming an unknown column (with the closest
// name) or an empty list.
ResultsTable select_columns(const ResultsTable& table, const std::string& list);

// The short selection `rheosweep run` prints at its end (one sweep), and
// the one `rheosweep results` prints as a table (with the sweep's name).
extern const char* const kSummaryColumns;
std::string table_columns();

nlohmann::ordered_json results_to_json(const ResultsTable& table);
void write_results_csv(std::ostream& out, const ResultsTable& table);
void write_results_table(std::ostream& out, const ResultsTable& table);
void write_results(std::ostream& out, const ResultsTable& table, ResultsFormat format);

// --phi / --rate: one value or LO:HI (see top).
struct NumberFilter {
  double lo = 0.0, hi = 0.0;
  bool matches(double x) const;
};
inline constexpr double kFilterRelTolerance = 5e-4;
// Throws std::invalid_argument "FIELD: ..." for text that is neither.
NumberFilter parse_number_filter(const std::string& field, const std::string& text);

}  // namespace rheo
