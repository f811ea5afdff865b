#include "scheduler/results_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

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

// A mean written down to the error's second significant digit, and the
// error to two digits: "2.013e-04 ± 4.1e-06".
std::string with_error(double mean, double err) {
  if (!(err > 0.0) || mean == 0.0) return fixed("%.4g", mean) + " ± " + fixed("%.2g", err);
  const int digits = static_cast<int>(std::floor(std::log10(std::abs(mean))) - std::floor(std::log10(err))) + 1;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", std::clamp(digits, 1, 8), mean);
  return std::string(buf) + " ± " + fixed("%.1e", err);
}

}  // namespace

ResultsFormat results_format_from_string(const std::string& s) {
  if (s == "table") return ResultsFormat::table;
  if (s == "csv") return ResultsFormat::csv;
  if (s == "json") return ResultsFormat::json;
  throw std::invalid_argument("--format: must be table, csv or json (got \"" + s + "\")");
}

json results_to_json(const std::vector<ResultRow>& rows) {
  json out = json::array();
  for (const ResultRow& r : rows) {
    json o;
    o["job_id"] = r.job_id;
    o["sweep"] = r.sweep;
    o["phi"] = r.phi;
    o["rate"] = r.rate;
    o["state"] = to_string(r.state);
    o["attempt"] = r.attempt;
    o["reason"] = r.reason;
    o["status"] = r.has_result ? json(r.status) : json(nullptr);
    o["strain"] = r.has_result ? json(r.strain) : json(nullptr);
    o["steps"] = r.has_result ? json(r.steps) : json(nullptr);
    o["wall_s"] = r.has_result ? json(r.wall_s) : json(nullptr);
    o["target_met"] = r.has_result ? json(r.target_met) : json(nullptr);
    for (const std::string& n : headline_observables()) {
      auto it = r.observables.find(n);
      o[n] = it == r.observables.end() ? json(nullptr) : json(it->second.first);
      o[n + "_err"] = it == r.observables.end() ? json(nullptr) : json(it->second.second);
    }
    out.push_back(std::move(o));
  }
  return out;
}

void write_results_csv(std::ostream& out, const std::vector<ResultRow>& rows) {
  out << "job_id,sweep,phi,rate,state,attempt,status,reason,strain,steps,wall_s,target_met";
  for (const std::string& n : headline_observables()) out << ',' << n << ',' << n << "_err";
  out << '\n';
  for (const ResultRow& r : rows) {
    out << r.job_id << ',' << csv_field(r.sweep) << ',' << exact(r.phi) << ',' << exact(r.rate) << ','
        << to_string(r.state) << ',' << r.attempt << ',';
    if (r.has_result)
      out << r.status << ',' << csv_field(r.reason) << ',' << exact(r.strain) << ',' << r.steps << ','
          << exact(r.wall_s) << ',' << (r.target_met ? "true" : "false");
    else
      out << ',' << csv_field(r.reason) << ",,,,";
    for (const std::string& n : headline_observables()) {
      auto it = r.observables.find(n);
      if (it == r.observables.end())
        out << ",,";
      else
        out << ',' << exact(it->second.first) << ',' << exact(it->second.second);
    }
    out << '\n';
  }
}

void write_results_table(std::ostream& out, const std::vector<ResultRow>& rows) {
  if (rows.empty()) {
    out << "no jobs match\n";
    return;
  }
  std::vector<std::string> shown;  // headline observables some row has
  for (const std::string& n : headline_observables())
    if (std::any_of(rows.begin(), rows.end(), [&](const ResultRow& r) { return r.observables.count(n) > 0; }))
      shown.push_back(n);
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head = {"job", "sweep", "phi", "rate", "state", "status", "strain"};
  head.insert(head.end(), shown.begin(), shown.end());
  head.push_back("note");
  cells.push_back(head);
  for (const ResultRow& r : rows) {
    std::vector<std::string> c = {r.job_id.substr(0, 12), r.sweep, fixed("%.6g", r.phi), fixed("%.4g", r.rate),
                                  to_string(r.state), r.has_result ? r.status : "-",
                                  r.has_result ? fixed("%.4g", r.strain) : "-"};
    for (const std::string& n : shown) {
      auto it = r.observables.find(n);
      c.push_back(it == r.observables.end() ? "-" : with_error(it->second.first, it->second.second));
    }
    std::string note = r.reason;
    if (r.has_result && !r.target_met && r.state == JobState::done) note = note.empty() ? "error target not met" : note;
    c.push_back(note);
    cells.push_back(std::move(c));
  }
  // Column widths in characters as printed; "±" is one character, two bytes.
  auto width = [](const std::string& s) {
    std::size_t w = 0;
    for (unsigned char ch : s) w += (ch & 0xC0) != 0x80;
    return w;
  };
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

void write_results(std::ostream& out, const std::vector<ResultRow>& rows, ResultsFormat format) {
  switch (format) {
    case ResultsFormat::table: write_results_table(out, rows); break;
    case ResultsFormat::csv: write_results_csv(out, rows); break;
    case ResultsFormat::json: out << results_to_json(rows).dump(1) << '\n'; break;
  }
}

}  // namespace rheo
