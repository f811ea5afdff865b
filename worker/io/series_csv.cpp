#include "worker/io/series_csv.h"

#include <charconv>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "worker/io/text_fields.h"

namespace rheo::io {

namespace {

// The columns stored as they are, by name; step, sigma and p are derived
// (column() below).
const std::vector<std::pair<std::string, std::vector<double> ScalarSeries::*>>& stored() {
  static const std::vector<std::pair<std::string, std::vector<double> ScalarSeries::*>> t = {
      {"strain", &ScalarSeries::strain},         {"pxx", &ScalarSeries::pxx},
      {"pxy", &ScalarSeries::pxy},               {"pyx", &ScalarSeries::pyx},
      {"pyy", &ScalarSeries::pyy},               {"n_contacts", &ScalarSeries::n_contacts},
      {"n_sliding", &ScalarSeries::n_sliding},   {"n_rattlers", &ScalarSeries::n_rattlers},
      {"z_nr", &ScalarSeries::z_nr},             {"gamma_visc", &ScalarSeries::gamma_visc},
      {"gamma_dashpot", &ScalarSeries::gamma_dashpot}, {"gamma_slide", &ScalarSeries::gamma_slide},
      {"u2", &ScalarSeries::u2},                 {"var_omega", &ScalarSeries::var_omega},
  };
  return t;
}

std::string allowed() {
  std::string a;
  for (const auto& c : series_columns()) a += (a.empty() ? "" : ", ") + c;
  return a;
}

void put(std::ostream& out, double v) {
  if (v == 0.0) v = 0.0;  // "0", never "-0" (sigma = -P_yx at P_yx = 0)
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  out.write(buf, r.ptr - buf);
}

// The named column of s; throws std::invalid_argument for an unknown name.
std::vector<double> column(const ScalarSeries& s, const std::string& name) {
  if (name == "step") return {s.step.begin(), s.step.end()};
  if (name == "sigma") return s.sigma();
  if (name == "p") return s.pressure();
  for (const auto& [n, member] : stored())
    if (n == name) return s.*member;
  throw std::invalid_argument("--columns: unknown column '" + name + "' (allowed: " + allowed() + ")");
}

}  // namespace

const std::vector<std::string>& series_columns() {
  static const std::vector<std::string> names = {"step", "strain", "sigma", "p", "pxx", "pxy",
                                                 "pyx", "pyy", "n_contacts", "n_sliding", "n_rattlers",
                                                 "z_nr", "gamma_visc", "gamma_dashpot", "gamma_slide", "u2",
                                                 "var_omega"};
  return names;
}

void write_series_csv(std::ostream& out, const ScalarSeries& s, const std::vector<std::string>& columns) {
  const std::vector<std::string>& names = columns.empty() ? series_columns() : columns;
  std::vector<std::vector<double>> chosen;
  for (const auto& name : names) chosen.push_back(column(s, name));
  for (std::size_t k = 0; k < names.size(); ++k) out << (k ? "," : "") << names[k];
  out << "\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      if (k) out << ',';
      put(out, chosen[k][i]);
    }
    out << '\n';
  }
}

std::map<std::string, std::vector<double>> read_series_csv(const std::string& path,
                                                           const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ":1: empty file (expected a header line)");
  const std::vector<std::string> header = split(without_cr(line), ',');
  if (header.empty()) throw std::runtime_error(path + ":1: empty header line (expected column names)");
  std::vector<std::size_t> where;
  for (const auto& c : columns) {
    std::size_t k = 0;
    while (k < header.size() && header[k] != c) ++k;
    if (k == header.size()) throw std::runtime_error(path + ":1: no column '" + c + "' in the header");
    where.push_back(k);
  }
  std::map<std::string, std::vector<double>> out;
  for (const auto& c : columns) out[c];
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    line = without_cr(line);
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(f.size()) +
                               " fields, the header has " + std::to_string(header.size()));
    for (std::size_t k = 0; k < columns.size(); ++k) {
      double v = 0.0;
      if (!parse_double(f[where[k]], v))
        throw std::runtime_error(path + ":" + std::to_string(number) + ": column '" + columns[k] +
                                 "': not a finite number: '" + f[where[k]] + "'");
      out[columns[k]].push_back(v);
    }
  }
  return out;
}

}  // namespace rheo::io
