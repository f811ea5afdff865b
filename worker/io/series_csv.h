#pragma once
// A job's sampled scalar series (common/scalar_series.h) as CSV: one header
// line of column names, one line per sample, every number in the shortest
// form that reads back to the same double. `rheosweep-worker series` writes
// it from a checkpoint (worker/run/series_command.h); bench_stopping_replay
// reads it back to replay the stopping rule on a real series
// (docs/accuracy.md, "The stopping rule replayed on long runs").
//
// Columns: step, strain, then the per-sample quantities of docs/result.md
// "Observables": sigma (-P_yx), p ((P_xx + P_yy) / 2), pxx, pxy, pyx, pyy,
// n_contacts, n_sliding, n_rattlers, z_nr, gamma_visc, gamma_dashpot,
// gamma_slide, u2, var_omega.

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "common/scalar_series.h"

namespace rheo::io {

// Every column name, in the order of a full file.
const std::vector<std::string>& series_columns();

// Writes the chosen columns (empty: all of them), in the order given.
// Throws std::invalid_argument naming an unknown column and the allowed ones.
void write_series_csv(std::ostream& out, const ScalarSeries& s, const std::vector<std::string>& columns = {});

// Reads the named columns of such a file (any subset, any order in the
// file; CRLF line ends and blank lines are accepted). Throws
// std::runtime_error with "PATH:LINE: reason" on a missing column, a line
// with another number of fields than the header, or a field that is not a
// finite number.
std::map<std::string, std::vector<double>> read_series_csv(const std::string& path,
                                                           const std::vector<std::string>& columns);

}  // namespace rheo::io
