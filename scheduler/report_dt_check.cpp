#include "scheduler/report_dt_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "scheduler/report_format.h"
#include "scheduler/report_replicas.h"

namespace rheo::report {

namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// Everything of pool_replicas' group key but dt.
using FamilyKey = std::tuple<double, double, int, double, double, double, double, double, std::string>;

FamilyKey family_of(const Point& p) {
  return {p.phi, p.rate, p.n, p.mu, p.k_n, p.k_t, p.gamma_n, p.zeta, p.from_file};
}

// A pooled point's runs; a point of one run is its own.
std::vector<const Point*> runs_of(const Point& p) {
  std::vector<const Point*> out;
  if (p.runs.empty()) out.push_back(&p);
  for (const Point& r : p.runs) out.push_back(&r);
  return out;
}

const Estimate* find(const Point& p, const std::string& name) {
  const auto it = p.observables.find(name);
  return it == p.observables.end() ? nullptr : &it->second;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double k = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= k, mb /= k;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : kUnknown;
}

DtCheck compare(const Point& p, const Point& ref, const std::string& name) {
  DtCheck c;
  c.point = &p;
  c.reference = &ref;
  c.observable = name;
  const Estimate& a = *find(p, name);
  const Estimate& b = *find(ref, name);
  c.difference = c.difference_err = kUnknown;
  if (b.mean != 0.0) {
    c.difference = a.mean / b.mean - 1.0;
    c.difference_err = std::hypot(a.stderr_ / b.mean, a.mean * b.stderr_ / (b.mean * b.mean));
  }
  c.bias_bound = dt_bias_bound(p);
  // The seeds run at both dt: one pair each (pool_replicas keeps one run per seed).
  std::map<std::uint64_t, const Estimate*> at_ref;
  for (const Point* r : runs_of(ref))
    if (const Estimate* e = find(*r, name)) at_ref[r->seed] = e;
  std::vector<Estimate> pairs;
  std::vector<double> level, level_ref;
  for (const Point* r : runs_of(p)) {
    const Estimate* e = find(*r, name);
    const auto it = at_ref.find(r->seed);
    if (!e || it == at_ref.end()) continue;
    const Estimate& f = *it->second;
    const double scale = b.mean != 0.0 ? b.mean : 1.0;  // not used when the mean is 0 (below)
    pairs.push_back({(e->mean - f.mean) / scale, std::hypot(e->stderr_, f.stderr_) / std::abs(scale), 0.0});
    level.push_back(e->mean);
    level_ref.push_back(f.mean);
  }
  c.paired = static_cast<int>(pairs.size());
  c.paired_difference = c.paired_err = c.correlation = kUnknown;
  if (pairs.size() >= 2 && b.mean != 0.0) {
    const Pooled q = pool_runs(pairs);
    c.paired_difference = q.estimate.mean;
    c.paired_err = q.estimate.stderr_;
  }
  if (pairs.size() >= 3) c.correlation = pearson(level, level_ref);
  return c;
}

}  // namespace

bool dt_changed(const Point& p) {
  for (const Point* r : runs_of(p))
    for (const char* note : {"retry", "dt_halved", "dt_change"})
      if (r->notes.count(note)) return true;
  return false;
}

std::vector<DtCheck> dt_checks(const std::vector<Point>& pooled, std::size_t* left_out) {
  if (left_out) *left_out = 0;
  std::map<FamilyKey, std::vector<const Point*>> families, changed;
  for (const Point& p : pooled) (dt_changed(p) ? changed : families)[family_of(p)].push_back(&p);
  if (left_out)
    for (const auto& [key, members] : changed)
      if (members.size() > 1 || families.count(key)) *left_out += members.size();
  std::vector<DtCheck> out;
  for (auto& [key, members] : families) {
    if (members.size() < 2) continue;
    std::sort(members.begin(), members.end(), [](const Point* a, const Point* b) { return a->dt > b->dt; });
    const Point& ref = *members.back();
    for (const Point* p : members) {
      if (p->dt == ref.dt) continue;  // the reference itself (pool_replicas leaves one point per dt)
      std::set<std::string> names;
      for (const auto& [n, e] : p->observables)
        if (find(ref, n)) names.insert(n);
      for (const std::string& n : names) out.push_back(compare(*p, ref, n));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const DtCheck& a, const DtCheck& b) {
    return a.point->phi != b.point->phi ? a.point->phi < b.point->phi : a.point->rate < b.point->rate;
  });
  return out;
}

std::string dt_checks_csv(const std::vector<DtCheck>& checks) {
  std::ostringstream s;
  s << "phi,rate,n,mu,dt,runs,dt_ref,runs_ref,observable,difference,difference_err,paired,paired_difference,"
       "paired_err,correlation,dt_bias_bound\n";
  for (const DtCheck& c : checks) {
    const Point& p = *c.point;
    s << shortest(p.phi) << ',' << shortest(p.rate) << ',' << p.n << ',' << shortest(p.mu) << ',' << shortest(p.dt)
      << ',' << run_count(p) << ',' << shortest(c.reference->dt) << ',' << run_count(*c.reference) << ','
      << c.observable << ',' << shortest_or_empty(c.difference) << ','
      << shortest_or_empty(c.difference_err) << ',' << c.paired << ','
      << shortest_or_empty(c.paired_difference) << ',' << shortest_or_empty(c.paired_err) << ','
      << shortest_or_empty(c.correlation) << ','
      << shortest(c.bias_bound) << "\n";
  }
  return s.str();
}

}  // namespace rheo::report
