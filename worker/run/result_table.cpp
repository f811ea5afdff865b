#include "worker/run/result_table.h"

#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "common/estimate_format.h"

namespace rheo {

namespace {

std::string num(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// docs/result.md's order; anything else (microstructure groups) follows by name.
const std::vector<std::string>& scalar_order() {
  static const std::vector<std::string> order = {
      "sigma", "p", "eta", "mu_m", "pxx", "pyy", "pxy", "pyx",
      "z", "z_nr", "sliding_fraction", "rattler_fraction",
      "gamma_total", "gamma_visc", "gamma_fric", "gamma_slide", "gamma_dashpot", "closure",
      "delta_v", "delta_omega", "dv_over_domega"};
  return order;
}

}  // namespace

void write_result_table(std::ostream& out, const Result& r) {
  const JobSpec& j = r.job;
  out << "job       phi " << num("%g", j.phi) << "  rate " << num("%g", j.rate) << "  N " << j.n << "  seed "
      << j.seed << "  mu " << num("%g", j.model.mu) << "  dt " << num("%g", j.numerics.dt) << "\n";
  out << "status    " << to_string(r.status);
  if (!r.reason.empty()) out << " (" << r.reason << ")";
  out << "\n";
  out << "target    rel. stderr of sigma <= " << num("%g", j.run.rel_error) << ": " << (r.target_met ? "met" : "not met")
      << "\n";
  out << "strain    " << num("%.4g", r.strain) << " (steady state from " << num("%.4g", r.steady_state_strain)
      << ")\n";
  out << "steps     " << r.steps << "\n";
  out << "wall      " << num("%.3g", r.wall_s) << " s, " << num("%.3g", r.particle_steps_per_s)
      << " particle-steps/s\n";
  if (r.observables.empty()) {
    out << "observables: none\n";
  } else {
    out << "\n";
    char head[128];
    std::snprintf(head, sizeof head, "%-18s %26s %9s\n", "observable", "mean ± stderr", "n_eff");
    out << head;
    std::set<std::string> shown;
    auto row = [&](const std::string& name, const Estimate& e) {
      char line[160];
      // "%26s" counts bytes: both lines hold one two-byte "±", so they align.
      std::snprintf(line, sizeof line, "%-18s %26s %8.1f\n", name.c_str(), with_error(e.mean, e.stderr_).c_str(),
                    e.n_eff);
      out << line;
      shown.insert(name);
    };
    for (const auto& name : scalar_order())
      if (auto it = r.observables.find(name); it != r.observables.end()) row(name, it->second);
    for (const auto& [name, e] : r.observables)
      if (!shown.count(name)) row(name, e);
  }
  if (!r.functions.empty()) {
    out << "\nfunctions:";
    for (const auto& [name, f] : r.functions) out << " " << name << " (" << f.x.size() << " bins)";
    out << "\n";
  }
  for (const auto& [k, v] : r.notes) out << "note      " << k << ": " << v << "\n";
}

}  // namespace rheo
