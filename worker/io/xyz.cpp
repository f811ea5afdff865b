#include "worker/io/xyz.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "worker/geometry/lees_edwards.h"
#include "worker/io/text_fields.h"

namespace rheo::io {

namespace {

[[noreturn]] void fail(const std::string& name, long line, const std::string& why) {
  throw XyzError(name + ":" + std::to_string(line) + ": " + why);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

// key=value and key="quoted value" pairs of the comment line.
std::map<std::string, std::string> parse_keys(const std::string& s, const std::string& name) {
  std::map<std::string, std::string> keys;
  std::size_t p = 0;
  while (p < s.size()) {
    while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
    if (p >= s.size()) break;
    const std::size_t eq = s.find('=', p);
    const std::size_t sp = s.find_first_of(" \t", p);
    if (eq == std::string::npos || (sp != std::string::npos && sp < eq)) {
      // A bare word (a flag in extended XYZ): true.
      const std::size_t end = sp == std::string::npos ? s.size() : sp;
      keys[lower(s.substr(p, end - p))] = "T";
      p = end;
      continue;
    }
    const std::string key = lower(s.substr(p, eq - p));
    p = eq + 1;
    std::string value;
    if (p < s.size() && (s[p] == '"' || s[p] == '\'')) {
      const char q = s[p];
      const std::size_t close = s.find(q, p + 1);
      if (close == std::string::npos) fail(name, 2, "unterminated quote in " + key + "=");
      value = s.substr(p + 1, close - p - 1);
      p = close + 1;
    } else {
      const std::size_t end = s.find_first_of(" \t", p);
      value = s.substr(p, end == std::string::npos ? std::string::npos : end - p);
      p = end == std::string::npos ? s.size() : end;
    }
    keys[key] = value;
  }
  return keys;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

struct Column {
  std::string name;  // canonical: pos, radius, velo, omega, or other
  int first = 0, count = 0;
};

std::string canonical(const std::string& n) {
  const std::string l = lower(n);
  if (l == "pos" || l == "positions" || l == "position") return "pos";
  if (l == "radius" || l == "radii") return "radius";
  if (l == "velo" || l == "vel" || l == "velocities" || l == "velocity") return "velo";
  if (l == "omega" || l == "spin" || l == "angular_velocity") return "omega";
  return "other:" + l;
}

}  // namespace

Configuration read_xyz(std::istream& in, const std::string& name) {
  std::string line;
  if (!std::getline(in, line)) fail(name, 1, "empty file (expected the particle count)");
  const auto count_words = words(line);
  long n = 0;
  {
    double v = 0;
    if (count_words.size() != 1 || !parse_double(count_words[0], v) || v != std::floor(v) || v < 1 ||
        v > 1e9)
      fail(name, 1, "expected the particle count (an integer >= 1), got '" + line + "'");
    n = static_cast<long>(v);
  }
  if (!std::getline(in, line)) fail(name, 2, "missing the comment line (Lattice=, Properties=)");
  const auto keys = parse_keys(line, name);

  Configuration c;
  // Lattice: a square box, L along x and y (the z entry is free).
  const auto lat = keys.find("lattice");
  if (lat == keys.end()) fail(name, 2, "no Lattice=\"L 0 0 0 L 0 0 0 Lz\"");
  {
    const auto w = words(lat->second);
    std::vector<double> m(9);
    if (w.size() != 9) fail(name, 2, "Lattice must have 9 numbers, got " + std::to_string(w.size()));
    for (int k = 0; k < 9; ++k)
      if (!parse_double(w[k], m[k])) fail(name, 2, "Lattice: not a number '" + w[k] + "'");
    const double L = m[0];
    const bool square = m[1] == 0 && m[2] == 0 && m[3] == 0 && m[4] == L && m[5] == 0 && m[6] == 0 &&
                        m[7] == 0;
    if (!square || !(L > 0))
      fail(name, 2, "Lattice must be a square box \"L 0 0 0 L 0 0 0 Lz\" with L > 0, got \"" +
                        lat->second + "\"");
    c.L = L;
  }
  if (const auto pbc = keys.find("pbc"); pbc != keys.end()) {
    const auto w = words(pbc->second);
    if (w.size() < 2 || lower(w[0]) != "t" || lower(w[1]) != "t")
      fail(name, 2, "pbc must be periodic in x and y (\"T T F\"), got \"" + pbc->second + "\"");
  }
  for (const char* k : {"strain", "rate"}) {
    if (const auto it = keys.find(k); it != keys.end()) {
      double v = 0;
      if (!parse_double(it->second, v)) fail(name, 2, std::string(k) + ": not a number '" + it->second + "'");
      (std::string(k) == "strain" ? c.strain : c.rate) = v;
    }
  }
  bool lab_frame = false;
  if (const auto it = keys.find("velocity_frame"); it != keys.end()) {
    const std::string f = lower(it->second);
    if (f == "lab") lab_frame = true;
    else if (f != "peculiar") fail(name, 2, "velocity_frame must be peculiar or lab, got '" + it->second + "'");
    if (lab_frame && keys.find("rate") == keys.end())
      fail(name, 2, "velocity_frame=lab needs rate= to remove the affine flow");
  }

  // Properties=name:type:count:...
  const auto props = keys.find("properties");
  if (props == keys.end()) fail(name, 2, "no Properties= (e.g. species:S:1:pos:R:3:radius:R:1)");
  std::vector<Column> cols;
  int width = 0;
  {
    auto f = split(props->second, ':');
    if (!f.empty() && f.back().empty()) f.pop_back();  // a trailing ':' (accepted as before)
    if (f.empty() || f.size() % 3 != 0)
      fail(name, 2, "Properties must be name:type:count triples, got '" + props->second + "'");
    for (std::size_t k = 0; k < f.size(); k += 3) {
      double cnt = 0;
      if (!parse_double(f[k + 2], cnt) || cnt < 1 || cnt != std::floor(cnt))
        fail(name, 2, "Properties: count of '" + f[k] + "' must be a positive integer, got '" + f[k + 2] + "'");
      const std::string t = lower(f[k + 1]);
      if (t != "r" && t != "i" && t != "s" && t != "l")
        fail(name, 2, "Properties: type of '" + f[k] + "' must be R, I, S or L, got '" + f[k + 1] + "'");
      Column col{canonical(f[k]), width, static_cast<int>(cnt)};
      if (col.name.rfind("other:", 0) != 0 && t != "r")
        fail(name, 2, "Properties: '" + f[k] + "' must be real (R)");
      cols.push_back(col);
      width += col.count;
    }
  }
  auto find = [&](const std::string& n) -> const Column* {
    for (const auto& col : cols)
      if (col.name == n) return &col;
    return nullptr;
  };
  const Column* pos = find("pos");
  const Column* rad = find("radius");
  const Column* velo = find("velo");
  const Column* omega = find("omega");
  if (!pos) fail(name, 2, "Properties has no pos column");
  if (pos->count != 2 && pos->count != 3) fail(name, 2, "pos must have 2 or 3 components, got " + std::to_string(pos->count));
  if (!rad) fail(name, 2, "Properties has no radius column");
  if (rad->count != 1) fail(name, 2, "radius must have 1 component");
  if (velo && velo->count != 2 && velo->count != 3) fail(name, 2, "velo must have 2 or 3 components");
  if (omega && omega->count != 1 && omega->count != 3) fail(name, 2, "omega must have 1 or 3 components");

  c.x.resize(n), c.y.resize(n), c.radius.resize(n);
  if (velo) c.ux.resize(n), c.uy.resize(n);
  if (omega) c.omega.resize(n);
  const auto box = LeesEdwardsBox::of(c);
  std::vector<double> v(width);
  for (long i = 0; i < n; ++i) {
    const long ln = i + 3;
    if (!std::getline(in, line))
      fail(name, ln, "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " particle lines");
    const auto w = words(line);
    if (static_cast<int>(w.size()) != width)
      fail(name, ln, "expected " + std::to_string(width) + " columns (Properties), got " + std::to_string(w.size()));
    for (const auto& col : cols) {
      if (col.name.rfind("other:", 0) == 0) continue;
      for (int k = col.first; k < col.first + col.count; ++k)
        if (!parse_double(w[k], v[k]))
          fail(name, ln, "column " + std::to_string(k + 1) + " (" + col.name + "): not a number '" + w[k] + "'");
    }
    double x = v[pos->first], y = v[pos->first + 1];
    const double r = v[rad->first];
    if (!(r > 0)) fail(name, ln, "radius must be > 0, got " + w[rad->first]);
    if (velo) {
      c.ux[i] = v[velo->first] - (lab_frame ? c.rate * y : 0.0);
      c.uy[i] = v[velo->first + 1];
    }
    if (omega) c.omega[i] = v[omega->first + omega->count - 1];
    box.wrap(x, y);
    c.x[i] = x, c.y[i] = y, c.radius[i] = r;
  }
  while (std::getline(in, line)) {
    if (!words(line).empty())
      fail(name, n + 3, "more lines than the " + std::to_string(n) + " particles line 1 announces");
  }
  return c;
}

Configuration read_xyz_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw XyzError(path + ": cannot open");
  return read_xyz(in, path);
}

namespace {
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

void write_xyz(std::ostream& out, const Configuration& c) {
  const int n = c.size();
  const bool has_velo = static_cast<int>(c.ux.size()) == n && static_cast<int>(c.uy.size()) == n;
  const bool has_omega = static_cast<int>(c.omega.size()) == n;
  const std::string L = num(c.L);
  out << n << "\n";
  out << "Lattice=\"" << L << " 0 0 0 " << L << " 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1";
  if (has_velo) out << ":velo:R:3";
  if (has_omega) out << ":omega:R:1";
  out << " pbc=\"T T F\" strain=" << num(c.strain) << " rate=" << num(c.rate);
  if (has_velo) out << " velocity_frame=peculiar";
  out << "\n";
  // Species by size: the model's two diameters, 1 (A) and 1.4 (B).
  double rmin = c.radius.empty() ? 0 : *std::min_element(c.radius.begin(), c.radius.end());
  double rmax = c.radius.empty() ? 0 : *std::max_element(c.radius.begin(), c.radius.end());
  for (int i = 0; i < n; ++i) {
    const bool big = rmax > rmin && c.radius[i] > 0.5 * (rmin + rmax);
    out << (big ? "B" : "A") << ' ' << num(c.x[i]) << ' ' << num(c.y[i]) << " 0 " << num(c.radius[i]);
    if (has_velo) out << ' ' << num(c.ux[i]) << ' ' << num(c.uy[i]) << " 0";
    if (has_omega) out << ' ' << num(c.omega[i]);
    out << "\n";
  }
  if (!out) throw XyzError("write_xyz: stream failed");
}

void write_xyz_file(const std::string& path, const Configuration& c) {
  std::ofstream out(path);
  if (!out) throw XyzError(path + ": cannot open for writing");
  write_xyz(out, c);
  out.close();
  if (!out) throw XyzError(path + ": write failed");
}

void write_contacts(std::ostream& out, const Configuration& c) {
  out << "# contacts of the configuration beside it: i j fn ft sliding (indices from 0; fn > 0 repulsive; ft on i along t = (-n_y, n_x))\n";
  for (const Contact& k : c.contacts)
    out << k.i << ' ' << k.j << ' ' << num(k.fn) << ' ' << num(k.ft) << ' ' << (k.sliding ? 1 : 0) << "\n";
  if (!out) throw XyzError("write_contacts: stream failed");
}

}  // namespace rheo::io
