#include "scheduler/report_replicas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/chi_squared.h"
#include "common/dt_rule.h"
#include "common/stopping_rule.h"
#include "common/student_t.h"
#include "scheduler/report_format.h"

namespace rheo::report {

Pooled pool_runs(const std::vector<Estimate>& runs) {
  if (runs.empty()) throw std::invalid_argument("pool_runs: no runs");
  Pooled out;
  out.runs = static_cast<int>(runs.size());
  const double k = static_cast<double>(runs.size());
  double sum = 0.0, sum_var = 0.0, n_eff = 0.0, w_sum = 0.0, wx_sum = 0.0;
  bool all_errors = true;
  for (const Estimate& e : runs) {
    sum += e.mean;
    sum_var += e.stderr_ * e.stderr_;
    n_eff += e.n_eff;
    if (!(e.stderr_ > 0.0)) all_errors = false;
    else w_sum += 1.0 / (e.stderr_ * e.stderr_), wx_sum += e.mean / (e.stderr_ * e.stderr_);
  }
  const double mean = sum / k;
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  out.internal = std::sqrt(sum_var) / k;
  out.chi2 = out.p_value = unknown;
  if (runs.size() > 1) {
    double ss = 0.0;
    for (const Estimate& e : runs) ss += (e.mean - mean) * (e.mean - mean);
    out.dof = out.runs - 1;
    const double t = student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), out.dof);
    out.external = t * std::sqrt(ss / (k - 1.0)) / std::sqrt(k);
    if (all_errors) {
      const double m_w = wx_sum / w_sum;
      out.chi2 = 0.0;
      for (const Estimate& e : runs) out.chi2 += (e.mean - m_w) * (e.mean - m_w) / (e.stderr_ * e.stderr_);
      out.p_value = chi_squared_sf(out.chi2, out.dof);
    }
  }
  out.estimate.mean = mean;
  out.estimate.stderr_ = std::max(out.internal, out.external);
  out.estimate.n_eff = n_eff;
  return out;
}

bool Pooled::disagree() const { return p_value < kDisagreeP; }

namespace {

using GroupKey = std::tuple<double, double, int, double, double, double, double, double, double, std::string>;

GroupKey key_of(const Point& p) {
  return {p.phi, p.rate, p.n, p.mu, p.k_n, p.k_t, p.gamma_n, p.zeta, p.dt, p.from_file};
}

}  // namespace

bool pools_with(const Point& a, const Point& b) { return key_of(a) == key_of(b); }

namespace {

double sigma_n_eff(const Point& p) {
  const auto it = p.observables.find("sigma");
  return it == p.observables.end() ? 0.0 : it->second.n_eff;
}

// Bin by bin when every run has the function on the same bins; else the
// first run's.
Function1D pool_function(const std::vector<const Function1D*>& fs) {
  for (const Function1D* f : fs)
    if (f->x != fs.front()->x || f->value.size() != f->x.size() || f->err.size() != f->x.size()) return *fs.front();
  Function1D out = *fs.front();
  for (std::size_t b = 0; b < out.x.size(); ++b) {
    std::vector<Estimate> bin;
    for (const Function1D* f : fs) bin.push_back({f->value[b], f->err[b], 0.0});
    const Pooled pb = pool_runs(bin);
    out.value[b] = pb.estimate.mean;
    out.err[b] = pb.estimate.stderr_;
  }
  return out;
}

}  // namespace

std::vector<Estimate> run_estimates(const std::vector<Point>& runs, const std::string& name) {
  std::vector<Estimate> out;
  for (const Point& r : runs)
    if (auto it = r.observables.find(name); it != r.observables.end()) out.push_back(it->second);
  return out;
}

namespace {

Point pool_group(std::vector<Point> runs) {
  std::sort(runs.begin(), runs.end(), [](const Point& a, const Point& b) { return a.seed < b.seed; });
  Point out = runs.front();
  out.result_json.clear();
  out.observables.clear();
  out.functions.clear();
  out.job_id.clear();
  bool all_converged = true, all_by_rule = true;
  std::set<std::string> names, functions;
  for (const Point& r : runs) {
    out.job_id += (out.job_id.empty() ? "" : "+") + r.job_id;
    all_converged = all_converged && r.status == "converged";
    all_by_rule = all_by_rule && r.ended_by_rule();
    for (const auto& [n, e] : r.observables) names.insert(n);
    for (const auto& [n, f] : r.functions) functions.insert(n);
  }
  out.status = all_converged ? "converged" : all_by_rule ? "planned_length" : "budget_exhausted";
  for (const std::string& n : names) out.observables[n] = pool_runs(run_estimates(runs, n)).estimate;
  for (const std::string& n : functions) {
    std::vector<const Function1D*> have;
    for (const Point& r : runs)
      if (auto it = r.functions.find(n); it != r.functions.end()) have.push_back(&it->second);
    out.functions[n] = pool_function(have);
  }
  out.runs = std::move(runs);
  return out;
}

}  // namespace

std::vector<Point> pool_replicas(const std::vector<Point>& points, std::size_t* left_out) {
  if (left_out) *left_out = 0;
  std::map<GroupKey, std::size_t> slot;  // group -> index into groups
  std::vector<std::vector<Point>> groups;
  for (const Point& p : points) {
    auto [it, fresh] = slot.emplace(key_of(p), groups.size());
    if (fresh) groups.emplace_back();
    std::vector<Point>& g = groups[it->second];
    auto same_seed = std::find_if(g.begin(), g.end(), [&](const Point& q) { return q.seed == p.seed; });
    if (same_seed == g.end()) {
      g.push_back(p);
      continue;
    }
    if (left_out) ++*left_out;
    const double a = sigma_n_eff(p), b = sigma_n_eff(*same_seed);
    if (a > b || (a == b && p.job_id < same_seed->job_id)) *same_seed = p;
  }
  std::vector<Point> out;
  out.reserve(groups.size());
  for (auto& g : groups) out.push_back(g.size() == 1 ? std::move(g.front()) : pool_group(std::move(g)));
  // At one (phi, rate), the larger dt first (as the dt checks list them),
  // so that the order does not depend on the order of the inputs.
  std::stable_sort(out.begin(), out.end(), [](const Point& a, const Point& b) {
    if (a.phi != b.phi) return a.phi < b.phi;
    if (a.rate != b.rate) return a.rate < b.rate;
    return a.dt > b.dt;
  });
  return out;
}

double dt_bias_bound(const Point& p) {
  ModelParams m;
  m.kn = p.k_n;
  m.gamma_n = p.gamma_n;
  return dt_rule::bias_bound(p.rate, p.dt, m);
}

bool has_replicas(const std::vector<Point>& pooled) {
  return std::any_of(pooled.begin(), pooled.end(), [](const Point& p) { return p.runs.size() > 1; });
}

std::size_t run_count(const Point& p) { return p.runs.empty() ? 1 : p.runs.size(); }

std::string replicas_csv(const std::vector<Point>& pooled) {
  std::set<std::string> names;
  for (const Point& p : pooled)
    if (p.runs.size() > 1)
      for (const auto& [n, e] : p.observables) names.insert(n);
  std::ostringstream s;
  s << "phi,rate,n,mu,k_n,k_t,gamma_n,zeta,dt,dt_bias_bound,runs,seeds";
  for (const auto& n : names)
    s << ',' << n << ',' << n << "_err," << n << "_internal," << n << "_external," << n << "_chi2," << n << "_dof,"
      << n << "_p";
  s << "\n";
  for (const Point& p : pooled) {
    if (p.runs.size() < 2) continue;
    std::string seeds;
    for (const Point& r : p.runs) seeds += (seeds.empty() ? "" : " ") + std::to_string(r.seed);
    s << shortest(p.phi) << ',' << shortest(p.rate) << ',' << p.n << ',' << shortest(p.mu) << ','
      << shortest(p.k_n) << ',' << shortest(p.k_t) << ',' << shortest(p.gamma_n) << ',' << shortest(p.zeta) << ','
      << shortest(p.dt) << ',' << shortest(dt_bias_bound(p)) << ',' << p.runs.size() << ',' << seeds;
    for (const auto& n : names) {
      const std::vector<Estimate> have = run_estimates(p.runs, n);
      if (have.empty()) {
        s << ",,,,,,,";
        continue;
      }
      const Pooled q = pool_runs(have);
      s << ',' << shortest(q.estimate.mean) << ',' << shortest(q.estimate.stderr_) << ',' << shortest(q.internal)
        << ',' << shortest(q.external) << ',' << shortest_or_empty(q.chi2) << ',' << q.dof << ','
        << shortest_or_empty(q.p_value);
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace rheo::report
