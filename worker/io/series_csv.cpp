#include "worker/io/series_csv.h"

#include <charconv>
#include <fstream>
#include <functional>
#include <ostream>
#include <stdexcept>

#include "worker/io/text_fields.h"

namespace rheo::io {

namespace {

using Column = std::function<double(const ScalarSeries&, std::size_t)>;

const std::vector<std::pair<std::string, Column>>& table() {
  static const std::vector<std::pair<std::string, Column>> t = {
      {"step", [](const ScalarSeries& s, std::size_t i) { return static_cast<double>(s.step[i]); }},
      {"strain", [](const ScalarSeries& s, std::size_t i) { return s.strain[i]; }},
      {"sigma", [](const ScalarSeries& s, std::size_t i) { return 0.0 - s.pyx[i]; }},  // +0, not -0, at P_yx = 0
      {"p", [](const ScalarSeries& s, std::size_t i) { return 0.5 * (s.pxx[i] + s.pyy[i]); }},
      {"pxx", [](const ScalarSeries& s, std::size_t i) { return s.pxx[i]; }},
      {"pxy", [](const ScalarSeries& s, std::size_t i) { return s.pxy[i]; }},
      {"pyx", [](const ScalarSeries& s, std::size_t i) { return s.pyx[i]; }},
      {"pyy", [](const ScalarSeries& s, std::size_t i) { return s.pyy[i]; }},
      {"n_contacts", [](const ScalarSeries& s, std::size_t i) { return s.n_contacts[i]; }},
      {"n_sliding", [](const ScalarSeries& s, std::size_t i) { return s.n_sliding[i]; }},
      {"n_rattlers", [](const ScalarSeries& s, std::size_t i) { return s.n_rattlers[i]; }},
      {"z_nr", [](const ScalarSeries& s, std::size_t i) { return s.z_nr[i]; }},
      {"gamma_visc", [](const ScalarSeries& s, std::size_t i) { return s.gamma_visc[i]; }},
      {"gamma_dashpot", [](const ScalarSeries& s, std::size_t i) { return s.gamma_dashpot[i]; }},
      {"gamma_slide", [](const ScalarSeries& s, std::size_t i) { return s.gamma_slide[i]; }},
      {"u2", [](const ScalarSeries& s, std::size_t i) { return s.u2[i]; }},
      {"var_omega", [](const ScalarSeries& s, std::size_t i) { return s.var_omega[i]; }},
  };
  return t;
}

std::string allowed() {
  std::string a;
  for (const auto& c : series_columns()) a += (a.empty() ? "" : ", ") + c;
  return a;
}

void put(std::ostream& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  out.write(buf, r.ptr - buf);
}

}  // namespace

const std::vector<std::string>& series_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : table()) n.push_back(c.first);
    return n;
  }();
  return names;
}

void write_series_csv(std::ostream& out, const ScalarSeries& s, const std::vector<std::string>& columns) {
  std::vector<const Column*> chosen;
  const std::vector<std::string>& names = columns.empty() ? series_columns() : columns;
  for (const auto& name : names) {
    const Column* f = nullptr;
    for (const auto& c : table())
      if (c.first == name) f = &c.second;
    if (!f) throw std::invalid_argument("--columns: unknown column '" + name + "' (allowed: " + allowed() + ")");
    chosen.push_back(f);
  }
  for (std::size_t k = 0; k < names.size(); ++k) out << (k ? "," : "") << names[k];
  out << "\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      if (k) out << ',';
      put(out, (*chosen[k])(s, i));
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
