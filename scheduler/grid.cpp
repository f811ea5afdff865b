#include "scheduler/grid.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/job_json.h"

namespace rheo {

using nlohmann::json;

namespace {

// A grid this large is a typo, not a sweep (and would fill memory first).
constexpr std::size_t kMaxPoints = 1'000'000;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

double number(const std::string& field, const std::string& raw, const std::string& what) {
  const std::string s = trim(raw);
  if (s.empty()) throw GridError(field + ": empty " + what);
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x))
    throw GridError(field + ": " + what + " '" + s + "' is not a finite number");
  return x;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto k = s.find(sep, start);
    parts.push_back(s.substr(start, k == std::string::npos ? std::string::npos : k - start));
    if (k == std::string::npos) break;
    start = k + 1;
  }
  return parts;
}

std::vector<double> linear_range(const std::string& field, double start, double stop, double step) {
  if (!(step > 0.0)) throw GridError(field + ": range step must be > 0 (start:stop:step)");
  if (stop < start) throw GridError(field + ": range stop must be >= start (start:stop:step)");
  // Count from the rounded quotient so that 0.76:0.80:0.01 has 5 points even
  // though (0.80 - 0.76) / 0.01 = 3.9999999999999996.
  const double q = round12((stop - start) / step);
  if (q + 1.0 > static_cast<double>(kMaxPoints))
    throw GridError(field + ": range has more than " + std::to_string(kMaxPoints) + " points");
  const auto n = static_cast<std::size_t>(std::floor(q)) + 1;
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) out.push_back(round12(start + static_cast<double>(k) * step));
  return out;
}

std::vector<double> log_range(const std::string& field, double start, double stop, const std::string& count) {
  const std::string digits = trim(count.substr(0, count.size() - 3));
  char* end = nullptr;
  const long n = digits.empty() ? 0 : std::strtol(digits.c_str(), &end, 10);
  if (digits.empty() || end != digits.c_str() + digits.size() || n < 2 || static_cast<std::size_t>(n) > kMaxPoints)
    throw GridError(field + ": log range needs a point count >= 2 before 'log', e.g. 1e-6:1e-3:7log (got '" + count +
                    "')");
  if (!(start > 0.0 && stop > 0.0)) throw GridError(field + ": log range ends must be > 0");
  if (stop < start) throw GridError(field + ": log range stop must be >= start");
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  const double a = std::log(start), b = std::log(stop);
  for (long k = 0; k < n; ++k) {
    // x_k = start * (stop/start)^(k/(n-1)); the ends exactly as written.
    const double x = (k == 0) ? start : (k == n - 1) ? stop : std::exp(a + (b - a) * double(k) / double(n - 1));
    out.push_back(round12(x));
  }
  return out;
}

}  // namespace

double round12(double x) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return std::strtod(buf, nullptr);
}

std::vector<double> parse_axis(const std::string& field, const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) throw GridError(field + ": empty; give a list 0.78,0.79, a range 0.76:0.80:0.01 or 1e-6:1e-3:7log");
  if (t.find(':') != std::string::npos) {
    if (t.find(',') != std::string::npos)
      throw GridError(field + ": use either a list (a,b,c) or a range (start:stop:step), not both in '" + t + "'");
    const auto parts = split(t, ':');
    if (parts.size() != 3)
      throw GridError(field + ": a range is start:stop:step or start:stop:Nlog (got '" + t + "')");
    const double start = number(field, parts[0], "range start");
    const double stop = number(field, parts[1], "range stop");
    const std::string third = trim(parts[2]);
    if (third.size() >= 3 && third.compare(third.size() - 3, 3, "log") == 0) return log_range(field, start, stop, third);
    return linear_range(field, start, stop, number(field, third, "range step"));
  }
  std::vector<double> out;
  for (const std::string& item : split(t, ',')) out.push_back(number(field, item, "list value"));
  return out;
}

std::vector<double> axis_from_json(const std::string& field, const json& v) {
  if (v.is_string()) return parse_axis(field, v.get<std::string>());
  if (v.is_number()) return {v.get<double>()};
  if (v.is_array() && !v.empty()) {
    std::vector<double> out;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!v[k].is_number())
        throw GridError(field + "[" + std::to_string(k) + "]: must be a number (got " + v[k].dump() + ")");
      out.push_back(v[k].get<double>());
    }
    return out;
  }
  throw GridError(field + ": must be a non-empty list of numbers or a string like \"0.76:0.80:0.01\" (got " +
                  v.dump() + ")");
}

namespace {

std::uint64_t seed_number(const std::string& field, const std::string& raw, const std::string& what) {
  const std::string t = trim(raw);
  if (t.empty()) throw GridError(field + ": empty " + what);
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
  if (t[0] == '-' || t[0] == '+' || end != t.c_str() + t.size() || errno == ERANGE)
    throw GridError(field + ": " + what + " '" + t + "': seeds are integers in [0, 2^64)");
  return v;
}

std::vector<std::uint64_t> checked_seeds(const std::string& field, std::vector<std::uint64_t> out) {
  std::vector<std::uint64_t> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
  if (twice != sorted.end()) throw GridError(field + ": seed " + std::to_string(*twice) + " is given twice");
  return out;
}

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& field, const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) throw GridError(field + ": empty");
  if (t.find(':') != std::string::npos) {
    if (t.find(',') != std::string::npos)
      throw GridError(field + ": use either a list (21,22) or a range (21:28:1), not both");
    const auto parts = split(t, ':');
    if (parts.size() != 3) throw GridError(field + ": a seed range is start:stop:step (got '" + t + "')");
    const std::uint64_t start = seed_number(field, parts[0], "range start");
    const std::uint64_t stop = seed_number(field, parts[1], "range stop");
    const std::uint64_t step = seed_number(field, parts[2], "range step");
    if (step == 0) throw GridError(field + ": range step must be > 0 (start:stop:step)");
    if (stop < start) throw GridError(field + ": range stop must be >= start (start:stop:step)");
    const std::uint64_t count = (stop - start) / step;  // one fewer than the points
    if (count >= kMaxPoints) throw GridError(field + ": range has more than " + std::to_string(kMaxPoints) + " points");
    std::vector<std::uint64_t> out;
    for (std::uint64_t k = 0; k <= count; ++k) out.push_back(start + k * step);
    return out;
  }
  std::vector<std::uint64_t> out;
  for (const std::string& item : split(t, ',')) out.push_back(seed_number(field, item, "list value"));
  return checked_seeds(field, std::move(out));
}

std::vector<std::uint64_t> seeds_from_json(const std::string& field, const json& v) {
  if (v.is_string()) return parse_seeds(field, v.get<std::string>());
  if (v.is_number_unsigned()) return {v.get<std::uint64_t>()};
  if (v.is_array() && !v.empty()) {
    std::vector<std::uint64_t> out;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!v[k].is_number_unsigned())
        throw GridError(field + "[" + std::to_string(k) + "]: seeds are integers in [0, 2^64) (got " + v[k].dump() +
                        ")");
      out.push_back(v[k].get<std::uint64_t>());
    }
    return checked_seeds(field, std::move(out));
  }
  throw GridError(field + ": must be a non-negative integer, a list of them or a string like \"21:28:1\" (got " +
                  v.dump() + ")");
}

std::string SweepRequest::shape() const {
  std::string s = std::to_string(phi.size()) + " phi x " + std::to_string(rate.size()) + " rates";
  if (!seeds.empty()) s += " x " + std::to_string(seeds.size()) + (seeds.size() == 1 ? " seed" : " seeds");
  return s;
}

SweepRequest build_sweep(const GridArgs& args) {
  SweepRequest req;
  std::vector<std::string> sets;
  std::optional<std::vector<double>> phi, rate;
  std::optional<std::vector<std::uint64_t>> seeds;
  if (args.grid_file) {
    json g;
    try {
      g = read_json_file(*args.grid_file);
    } catch (const JobError& e) {
      throw GridError(std::string("--grid ") + e.what());
    }
    const std::string where = "grid " + *args.grid_file;
    if (!g.is_object()) throw GridError(where + ": must be a JSON object with sweep, phi, rate and set");
    for (auto it = g.begin(); it != g.end(); ++it) {
      const std::string& k = it.key();
      const json& v = it.value();
      if (k == "sweep") {
        if (!v.is_string()) throw GridError(where + ": sweep: must be a string (got " + v.dump() + ")");
        req.sweep = v.get<std::string>();
      } else if (k == "phi") {
        phi = axis_from_json(where + ": phi", v);
      } else if (k == "rate") {
        rate = axis_from_json(where + ": rate", v);
      } else if (k == "seed") {
        seeds = seeds_from_json(where + ": seed", v);
      } else if (k == "set") {
        if (!v.is_object())
          throw GridError(where + ": set: must be an object of dotted keys, e.g. {\"run.strain_max\": 3}");
        for (auto s = v.begin(); s != v.end(); ++s) sets.push_back(s.key() + "=" + s.value().dump());
      } else {
        throw GridError(where + ": " + k + ": unknown key; allowed: sweep, phi, rate, seed, set");
      }
    }
  }
  if (args.sweep) req.sweep = *args.sweep;
  if (args.phi) phi = parse_axis("--phi", *args.phi);
  if (args.rate) rate = parse_axis("--rate", *args.rate);
  if (args.seeds) seeds = parse_seeds("--seeds", *args.seeds);
  if (req.sweep.empty()) throw GridError("--sweep: required (or \"sweep\" in the grid file)");
  if (!phi) throw GridError("--phi: required (or \"phi\" in the grid file)");
  if (!rate) throw GridError("--rate: required (or \"rate\" in the grid file)");
  const std::size_t per_point = seeds ? seeds->size() : 1;
  if (static_cast<double>(phi->size()) * static_cast<double>(rate->size()) * static_cast<double>(per_point) >
      static_cast<double>(kMaxPoints))
    throw GridError("grid: " + std::to_string(phi->size() * rate->size() * per_point) + " jobs is more than " +
                    std::to_string(kMaxPoints));
  sets.insert(sets.end(), args.set.begin(), args.set.end());
  for (const std::string& s : sets) {
    const std::string key = s.substr(0, s.find('='));
    if (key == "phi" || key == "rate")
      throw GridError("--set " + key + ": the grid sets " + key + "; use --" + key + " instead");
    if (key == "seed" && seeds) throw GridError("--set seed: the grid has a seed axis; put the seed in --seeds");
  }
  json base = json::object();
  apply_overrides(base, sets);
  req.phi = *phi;
  req.rate = *rate;
  if (seeds) req.seeds = *seeds;
  req.specs.reserve(phi->size() * rate->size() * per_point);
  for (double p : *phi)
    for (double r : *rate)
      for (std::size_t k = 0; k < per_point; ++k) {
        json spec = base;
        spec["phi"] = p;
        spec["rate"] = r;
        if (seeds) spec["seed"] = (*seeds)[k];
        req.specs.push_back(std::move(spec));
      }
  return req;
}

}  // namespace rheo
