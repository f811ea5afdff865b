#pragma once
// What "stable" means for the stability suite: a job either returns
// a steady-state result that passes the physics checks below, or fails fast
// with status `unstable` and a reason that names the quantity that blew up
// and the strain where it did. Anything else (NaN in a result, a converged
// result with broken energy bookkeeping, a silent budget_exhausted after a
// blow-up) is a failure of the engine's blow-up detection.

#include <cctype>
#include <cstdlib>
#include <cmath>
#include <sstream>
#include <string>

#include "common/job_json.h"
#include "common/result.h"
#include "common/result_json.h"
#include "worker/run/job_runner.h"

namespace stability {

// The base job of the suite: small N so each case takes seconds, flow and
// dissipation observables (what the checks read), run to the strain budget.
inline rheo::JobSpec base_job(double phi, double rate, double strain) {
  rheo::JobSpec j;
  j.phi = phi;
  j.rate = rate;
  j.n = 100;
  j.seed = 11;
  j.run.strain_max = strain;
  j.run.strain_transient_min = 0.25 * strain;
  j.run.rel_error = 1e-6;  // never met: run the whole budget, so the case integrates what it says
  j.observables = {"flow", "contacts", "dissipation"};
  return j;
}

inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline bool finite_estimates(const rheo::Result& r, std::string& bad) {
  for (const auto& [name, e] : r.observables)
    if (!std::isfinite(e.mean) || !std::isfinite(e.stderr_) || e.stderr_ < 0 || !std::isfinite(e.n_eff)) {
      bad = name;
      return false;
    }
  return true;
}

// Empty when r is an honest `unstable`: the reason names what blew up and at
// which strain, the run stopped before its budget, and no estimate is NaN.
inline std::string unstable_problems(const rheo::Result& r) {
  std::ostringstream why;
  const std::string reason = lower(r.reason);
  if (r.status != rheo::Status::unstable) why << "status " << rheo::to_string(r.status) << ", not unstable; ";
  if (reason.find("strain") == std::string::npos) why << "reason does not give the strain: '" << r.reason << "'; ";
  // The runner's reason starts with the detector's kind ("overlap: max
  // overlap 0.61 R_small ..."); the kind, not words inside the detail, says
  // what blew up (the energy-balance detail mentions kinetic energy too).
  const std::string kind = r.reason.substr(0, r.reason.find(':'));
  if (kind != "nan" && kind != "overlap" && kind != "kinetic_energy" && kind != "energy_balance")
    why << "reason names no detector (nan, overlap, kinetic_energy, energy_balance): '" << r.reason << "'; ";
  if (!(r.strain < r.job.run.strain_max)) why << "did not stop early (strain " << r.strain << "); ";
  std::string bad;
  if (!finite_estimates(r, bad)) why << "estimate " << bad << " is not finite; ";
  try {
    (void)rheo::result_to_json(r);
  } catch (const std::exception& e) {
    why << "result does not serialise: " << e.what();
  }
  return why.str();
}

// Largest |closure| a correct integrator may show on top of its statistical
// error: the energy bookkeeping of velocity Verlet at dt <= t_c / 10 is
// good to well under a percent (docs/accuracy.md: below 2 % at the default dt); a
// few percent here is the suite's "a few %" for dt up to the stability limit.
constexpr double kClosureTolerance = 0.03;

// Empty when r is a steady-state result that passes the physics checks:
// finite estimates, sigma > 0 and p > 0 under positive shear, the power
// balance sigma gdot L^2 = Gamma_visc + Gamma_slide + Gamma_dashpot closing
// within 3 stderr + kClosureTolerance, and a symmetric mean stress:
// |pxy - pyx| within 4 combined stderr plus `antisym_allowance` * p.
// (Torque balance makes the mean contact stress symmetric up to the lever-arm
// term sum delta F_t / L^2, see test_torque_balance.cpp; callers pass the
// allowance that test bounds.)
inline std::string physics_problems(const rheo::Result& r, double antisym_allowance) {
  std::ostringstream why;
  if (!rheo::finished_run(r.status)) {
    why << "status " << rheo::to_string(r.status) << " (" << r.reason << ")";
    return why.str();
  }
  std::string bad;
  if (!finite_estimates(r, bad)) why << "estimate " << bad << " is not finite; ";
  for (const char* name : {"sigma", "p", "pxy", "pyx", "closure"})
    if (!r.observables.count(name)) why << "no " << name << "; ";
  if (!why.str().empty()) return why.str();
  const auto& o = r.observables;
  const rheo::Estimate sigma = o.at("sigma"), p = o.at("p"), pxy = o.at("pxy"), pyx = o.at("pyx"),
                       closure = o.at("closure");
  if (!(sigma.mean > 0)) why << "sigma " << sigma.mean << " not > 0; ";
  if (!(p.mean > 0)) why << "p " << p.mean << " not > 0; ";
  if (!(std::fabs(closure.mean) <= 3 * closure.stderr_ + kClosureTolerance))
    why << "closure " << closure.mean << " +- " << closure.stderr_ << "; ";
  const double asym_err = std::hypot(pxy.stderr_, pyx.stderr_);
  if (!(std::fabs(pxy.mean - pyx.mean) <= 4 * asym_err + antisym_allowance * p.mean))
    why << "pxy " << pxy.mean << " vs pyx " << pyx.mean << " (err " << asym_err << ", p " << p.mean << "); ";
  try {
    (void)rheo::result_to_json(r);
  } catch (const std::exception& e) {
    why << "result does not serialise: " << e.what();
  }
  return why.str();
}

inline std::string describe(const rheo::Result& r) {
  std::ostringstream os;
  os << rheo::to_string(r.status) << " at strain " << r.strain << " after " << r.steps << " steps";
  if (!r.reason.empty()) os << " (" << r.reason << ")";
  for (const char* name : {"sigma", "p", "closure", "pxy", "pyx"}) {
    auto it = r.observables.find(name);
    if (it != r.observables.end()) os << "; " << name << " " << it->second.mean << " +- " << it->second.stderr_;
  }
  return os.str();
}

// For the long variant (RHEO_STABILITY_LONG=1).
inline bool long_variant() {
  const char* v = std::getenv("RHEO_STABILITY_LONG");
  return v && std::string(v) == "1";
}

}  // namespace stability
