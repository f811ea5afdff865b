#pragma once
// `rheosweep results` output: a table for people, CSV for spreadsheets and
// pandas, JSON for programs. Every format carries, for each headline
// observable NAME (sqlite_schema.h headline_observables()), NAME and
// NAME_err; JSON and CSV always carry all of them (null / empty when a job has
// no value), the table only those that some row has.
//
// JSON: one array of objects with job_id, sweep, phi, rate, state, attempt,
// status, reason, strain, steps, wall_s, target_met and the NAME / NAME_err
// pairs; a job without a result has null in the result fields.

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scheduler/store.h"

namespace rheo {

enum class ResultsFormat { table, csv, json };

// Throws std::invalid_argument("--format: must be table, csv or json (got X)").
ResultsFormat results_format_from_string(const std::string& s);

nlohmann::json results_to_json(const std::vector<ResultRow>& rows);
void write_results_csv(std::ostream& out, const std::vector<ResultRow>& rows);
void write_results_table(std::ostream& out, const std::vector<ResultRow>& rows);
void write_results(std::ostream& out, const std::vector<ResultRow>& rows, ResultsFormat format);

}  // namespace rheo
