#include "scheduler/results_format.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/estimate_format.h"
#include "common/suggest.h"
#include "scheduler/sqlite_schema.h"

namespace rheo {

using nlohmann::json;

namespace {

// Full precision for machines: shortest text that reads back the same double.
std::string exact(double x) { return json(x).dump(); }

std::string fixed(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const std::vector<std::string>& job_columns() {
  static const std::vector<std::string> c = {
      "job_id", "sweep",  "phi",    "rate", "state",       "attempt",          "status",
      "reason", "strain", "steady_state_strain", "steps", "wall_s", "particle_steps_per_s", "target_met",
      "n",      "seed",   "mu",   "dt"};
  return c;
}

json parse_or_null(const std::string& text) {
  if (text.empty()) return nullptr;
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    return nullptr;  // the headline columns of the row still show
  }
}

json at_path(const json& j, std::initializer_list<const char*> path) {
  const json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return *p;
}

// Column widths in characters as printed; "±" is one character, two bytes.
std::size_t width(const std::string& s) {
  std::size_t w = 0;
  for (unsigned char ch : s) w += (ch & 0xC0) != 0x80;
  return w;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string table_cell(const std::string& column, const json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return column == "job_id" ? v.get<std::string>().substr(0, 12) : v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  const double x = v.get<double>();
  if (column == "phi") return fixed("%.6g", x);
  if (ends_with(column, "_n_eff")) return fixed("%.0f", x);
  return fixed("%.4g", x);
}

}  // namespace

ResultsFormat results_format_from_string(const std::string& s) {
  if (s == "table") return ResultsFormat::table;
  if (s == "csv") return ResultsFormat::csv;
  if (s == "json") return ResultsFormat::json;
  throw std::invalid_argument("--format: must be table, csv or json (got \"" + s + "\")");
}

std::optional<std::size_t> ResultsTable::column(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) return std::nullopt;
  return static_cast<std::size_t>(it - columns.begin());
}

ResultsTable results_table(const std::vector<ResultRow>& rows) {
  std::vector<json> results, specs;
  std::set<std::string> other_obs, prov_keys;
  const auto& headline = headline_observables();
  for (const ResultRow& r : rows) {
    results.push_back(parse_or_null(r.result_json));
    specs.push_back(parse_or_null(r.spec_json));
    const json& res = results.back();
    if (res.is_object() && res.contains("observables") && res["observables"].is_object())
      for (const auto& [name, est] : res["observables"].items())
        if (std::find(headline.begin(), headline.end(), name) == headline.end()) other_obs.insert(name);
    if (res.is_object() && res.contains("provenance") && res["provenance"].is_object())
      for (const auto& [key, v] : res["provenance"].items()) prov_keys.insert(key);
  }
  std::vector<std::string> observables = headline;
  observables.insert(observables.end(), other_obs.begin(), other_obs.end());
  std::vector<std::string> prov;
  if (prov_keys.count("version")) prov.push_back("version");
  for (const auto& k : prov_keys)
    if (k != "version") prov.push_back(k);

  ResultsTable t;
  t.columns = job_columns();
  for (const auto& n : observables) {
    t.columns.push_back(n);
    t.columns.push_back(n + "_err");
    t.columns.push_back(n + "_n_eff");
  }
  for (const auto& k : prov) t.columns.push_back("provenance." + k);

  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ResultRow& r = rows[i];
    const json& res = results[i];
    const json& spec = specs[i];
    const bool has = r.has_result;
    std::vector<json> v = {r.job_id,
                           r.sweep,
                           r.phi,
                           r.rate,
                           to_string(r.state),
                           r.attempt,
                           has ? json(r.status) : json(nullptr),
                           r.reason,
                           has ? json(r.strain) : json(nullptr),
                           has ? at_path(res, {"steady_state_strain"}) : json(nullptr),
                           has ? json(r.steps) : json(nullptr),
                           has ? json(r.wall_s) : json(nullptr),
                           has ? at_path(res, {"particle_steps_per_s"}) : json(nullptr),
                           has ? json(r.target_met) : json(nullptr),
                           at_path(spec, {"n"}),
                           at_path(spec, {"seed"}),
                           at_path(spec, {"model", "mu"}),
                           nullptr};
    // dt: the one the result ran at (a retry may halve it), else the spec's.
    v.back() = has ? at_path(res, {"job", "numerics", "dt"}) : json(nullptr);
    if (v.back().is_null()) v.back() = at_path(spec, {"numerics", "dt"});
    for (const auto& n : observables) {
      json est = at_path(res, {"observables", n.c_str()});
      if (est.is_object()) {
        v.push_back(est.value("mean", json(nullptr)));
        v.push_back(est.value("stderr", json(nullptr)));
        v.push_back(est.value("n_eff", json(nullptr)));
      } else if (auto it = r.observables.find(n); it != r.observables.end()) {
        v.push_back(it->second.first);  // a headline column whose JSON did not parse
        v.push_back(it->second.second);
        v.push_back(nullptr);
      } else {
        v.insert(v.end(), 3, json(nullptr));
      }
    }
    for (const auto& k : prov) v.push_back(at_path(res, {"provenance", k.c_str()}));
    t.rows.push_back(std::move(v));
  }
  return t;
}

const char* const kSummaryColumns = "job_id,phi,rate,state,status,strain,sigma,sigma_err,p,p_err,eta,eta_err,mu_m,"
                                    "mu_m_err,z,z_err,reason";
std::string table_columns() {
  std::string c = kSummaryColumns;
  return c.insert(c.find(',') + 1, "sweep,");  // after job_id
}

ResultsTable select_columns(const ResultsTable& table, const std::string& list) {
  if (list == "all") return table;
  std::vector<std::size_t> keep;
  std::vector<std::string> names;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) continue;
    const auto k = table.column(name);
    if (!k) {
      const std::string near = closest_match(name, table.columns);
      throw std::invalid_argument("--columns: unknown column '" + name + "'" +
                                  (near.empty() ? "" : " (did you mean " + near + "?)") +
                                  "; the columns are the header of --format csv, or 'all'");
    }
    keep.push_back(*k);
    names.push_back(name);
  }
  if (keep.empty()) throw std::invalid_argument("--columns: give column names, e.g. phi,rate,sigma,sigma_err");
  ResultsTable out;
  out.columns = names;
  for (const auto& row : table.rows) {
    std::vector<json> v;
    for (std::size_t k : keep) v.push_back(row[k]);
    out.rows.push_back(std::move(v));
  }
  return out;
}

nlohmann::ordered_json results_to_json(const ResultsTable& t) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& row : t.rows) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < t.columns.size(); ++k) o[t.columns[k]] = nlohmann::ordered_json::parse(row[k].dump());
    out.push_back(std::move(o));
  }
  return out;
}

void write_results_csv(std::ostream& out, const ResultsTable& t) {
  for (std::size_t k = 0; k < t.columns.size(); ++k) out << (k ? "," : "") << csv_field(t.columns[k]);
  out << '\n';
  for (const auto& row : t.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k) out << ',';
      const json& v = row[k];
      if (v.is_null()) continue;
      if (v.is_string()) out << csv_field(v.get<std::string>());
      else if (v.is_number_float()) out << exact(v.get<double>());
      else out << v.dump();
    }
    out << '\n';
  }
}

void write_results_table(std::ostream& out, const ResultsTable& t) {
  if (t.rows.empty()) {
    out << "no jobs match\n";
    return;
  }
  // Which columns print, and how: NAME with NAME_err selected too is one
  // "mean ± err" cell; a column no row has is left out (the job's identity
  // columns always show); the reason goes last as "note".
  const std::set<std::string> always = {"job_id", "phi", "rate", "state"};
  auto some_row_has = [&](std::size_t k) {
    return std::any_of(t.rows.begin(), t.rows.end(), [&](const auto& row) { return !row[k].is_null(); });
  };
  struct Col {
    std::string head;
    std::size_t k;
    std::optional<std::size_t> err;
  };
  std::vector<Col> cols;
  std::optional<std::size_t> reason, state, status, target_met;
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    const std::string& c = t.columns[k];
    if (c == "state") state = k;
    if (c == "status") status = k;
    if (c == "target_met") target_met = k;
    if (c == "reason") {
      reason = k;
      continue;
    }
    if (ends_with(c, "_err") && t.column(c.substr(0, c.size() - 4))) continue;  // shown with its mean
    if (!always.count(c) && !some_row_has(k)) continue;
    cols.push_back({c == "job_id" ? "job" : c, k, t.column(c + "_err")});
  }
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head;
  for (const Col& c : cols) head.push_back(c.head);
  if (reason) head.push_back("note");
  cells.push_back(head);
  for (const auto& row : t.rows) {
    std::vector<std::string> line;
    for (const Col& c : cols) {
      const json& v = row[c.k];
      if (c.err && v.is_number() && row[*c.err].is_number())
        line.push_back(with_error(v.get<double>(), row[*c.err].get<double>()));
      else
        line.push_back(table_cell(t.columns[c.k], v));
    }
    if (reason) {
      std::string note = row[*reason].is_string() ? row[*reason].get<std::string>() : "";
      // target_met is true for every converged result, for a planned_length
      // one when its final error is within the target (docs/result.md).
      const bool unmet = (target_met && row[*target_met].is_boolean() && !row[*target_met].get<bool>()) ||
                         (status && row[*status] == "budget_exhausted");
      if (note.empty() && unmet && (!state || row[*state] == "done")) note = "error target not met";
      line.push_back(note);
    }
    cells.push_back(std::move(line));
  }
  std::vector<std::size_t> w(head.size(), 0);
  for (const auto& row : cells)
    for (std::size_t k = 0; k < row.size(); ++k) w[k] = std::max(w[k], width(row[k]));
  for (const auto& row : cells) {
    std::string line;
    for (std::size_t k = 0; k < row.size(); ++k) {
      line += row[k];
      if (k + 1 < row.size()) line += std::string(w[k] - width(row[k]) + 2, ' ');
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << '\n';
  }
}

void write_results(std::ostream& out, const ResultsTable& t, ResultsFormat format) {
  switch (format) {
    case ResultsFormat::table: write_results_table(out, t); break;
    case ResultsFormat::csv: write_results_csv(out, t); break;
    case ResultsFormat::json: out << results_to_json(t).dump(1) << '\n'; break;
  }
}

bool NumberFilter::matches(double x) const {
  const double tol_lo = kFilterRelTolerance * std::abs(lo), tol_hi = kFilterRelTolerance * std::abs(hi);
  return x >= lo - tol_lo && x <= hi + tol_hi;
}

NumberFilter parse_number_filter(const std::string& field, const std::string& text) {
  auto number = [&](const std::string& s) {
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x))
      throw std::invalid_argument(field + ": must be a number or a range LO:HI, e.g. 1e-4:1e-3 (got \"" + text +
                                  "\")");
    return x;
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    const double x = number(text);
    return {x, x};
  }
  const double lo = number(text.substr(0, colon)), hi = number(text.substr(colon + 1));
  if (lo > hi) throw std::invalid_argument(field + ": range LO:HI needs LO <= HI (got \"" + text + "\")");
  return {lo, hi};
}

}  // namespace rheo
