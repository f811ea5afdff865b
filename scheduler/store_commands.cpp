#include "scheduler/store_commands.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "common/job_json.h"
#include "scheduler/job_identity.h"
#include "scheduler/plan.h"
#include "scheduler/results_format.h"
#include "scheduler/store.h"

namespace rheo {

namespace {

// Bad input: one line, exit 2, nothing written.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

void require_existing(const std::string& db) {
  if (!std::filesystem::exists(db)) throw UsageError("--db " + db + ": no such database (submit creates one)");
}

double number(const std::string& field, const std::string& s) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x))
    throw UsageError(field + ": must be a number (got \"" + s + "\")");
  return x;
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string duration(double s) {
  if (s < 120) return fmt("%.0f s", s);
  if (s < 7200) return fmt("%.0f min", s / 60);
  if (s < 172800) return fmt("%.1f h", s / 3600);
  return fmt("%.1f days", s / 86400);
}

// Runs a command body with the exit-code contract of store_commands.h.
template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 2;
  } catch (const JobError& e) {
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 2;
  } catch (const GridError& e) {
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 2;
  } catch (const StoreError& e) {
    // An unknown sweep or id is the user's; SQLite trouble is ours. Both are
    // one line, and nothing was committed either way.
    std::cerr << "rheosweep: " << e.what() << '\n';
    return std::string(e.what()).rfind("sqlite:", 0) == 0 ? 1 : 2;
  } catch (const std::exception& e) {
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace

int submit_command(const std::string& db, const GridArgs& grid, bool warm_start) {
  return guarded([&] {
    const SweepRequest req = build_sweep(grid);
    // Validate every job before the file is even opened, so a bad grid
    // leaves no trace (not even a new empty database).
    for (const auto& spec : req.specs) job_from_json(spec);
    Store store(db);
    const SubmitCounts c = store.submit(req.sweep, req.specs, warm_start);
    std::cout << "sweep " << req.sweep << ": " << c.added << " added, " << c.existing << " existing ("
              << req.phi.size() << " phi x " << req.rate.size() << " rates"
              << (store.warm_start(req.sweep) ? ", warm start" : "") << ")\n";
    return 0;
  });
}

int status_command(const std::string& db, const StatusOptions& o) {
  return guarded([&] {
    require_existing(db);
    Store store(db);
    const StatusReport r = store.status(o.sweep, o.running_limit);
    std::int64_t total = 0;
    for (const auto& [s, n] : r.counts) total += n;
    std::cout << (o.sweep ? "sweep " + *o.sweep : db) << ": " << total << " jobs";
    for (const auto& [s, n] : r.counts) std::cout << "  " << to_string(s) << ' ' << n;
    std::cout << '\n';
    if (o.sweep && store.warm_start(*o.sweep))
      std::cout << "warm start: each phi chain runs from high to low rate (a queued job may wait for its source)\n";
    const std::int64_t remaining = r.counts.at(JobState::queued) + r.counts.at(JobState::running);
    if (r.jobs_per_hour > 0.0)
      std::cout << "throughput: " << fmt("%.3g", r.jobs_per_hour) << " jobs/h from " << r.completed_in_window
                << " completions in the last " << duration(r.window_s) << " (latest "
                << duration(r.now - *r.last_completion) << " ago)\n";
    // The ETA is the cost model's (scheduler/plan.h): the predicted work left
    // played out on the running workers, at the speed workers reported.
    if (remaining == 0) {
      std::cout << "nothing left to run\n";
    } else if (const auto eta = predict_eta(store, o.sweep)) {
      std::cout << "ETA " << duration(eta->seconds) << " for " << remaining << " jobs: "
                << fmt("%.3g", eta->particle_steps_left) << " particle-steps predicted on " << eta->workers
                << " workers at " << fmt("%.3g", eta->particle_steps_per_s) << " particle-steps/s each ("
                << (eta->measured_speed ? "as reported" : "prior, no worker has reported yet") << "; model from "
                << eta->observations << " finished jobs)\n";
    } else {
      std::cout << "ETA unknown for " << remaining << " jobs: nothing is running (is a scheduler serving " << db
                << "?)\n";
    }
    if (!r.running.empty()) {
      std::cout << "running (" << r.running.size() << " of " << r.running_total << "):\n";
      std::printf("  %-12s  %-16s  %-8s  %-9s  %-10s  %-19s  %-9s  %s\n", "job", "worker", "phi", "rate", "phase",
                  "strain done/target", "rel.err", "lease left");
      for (const JobRow& j : r.running) {
        const std::string strain = fmt("%.3g", j.progress.strain) + " / " + fmt("%.3g", j.progress.strain_target);
        const std::string err = j.progress.rel_error < 0 ? "-" : fmt("%.3g", j.progress.rel_error);
        const std::string lease = duration(std::max(0.0, j.lease_deadline - r.now));
        std::printf("  %-12s  %-16s  %-8.6g  %-9.4g  %-10s  %-19s  %-9s  %s\n", j.id.substr(0, 12).c_str(),
                    j.worker.substr(0, 16).c_str(), j.phi, j.rate, j.progress.phase.empty() ? "-" : j.progress.phase.c_str(),
                    strain.c_str(), err.c_str(), lease.c_str());
      }
      std::fflush(stdout);
    }
    return 0;
  });
}

int results_command(const std::string& db, const ResultsOptions& o) {
  return guarded([&] {
    ResultsFormat format;
    try {
      format = results_format_from_string(o.format);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    ResultFilter f;
    f.sweep = o.sweep;
    if (o.phi) f.phi = number("--phi", *o.phi);
    if (o.rate) f.rate = number("--rate", *o.rate);
    if (o.state) {
      try {
        f.state = job_state_from_string(*o.state);
      } catch (const StoreError& e) {
        throw UsageError(std::string("--") + e.what());
      }
    }
    require_existing(db);
    Store store(db);
    if (o.sweep && !store.has_sweep(*o.sweep)) throw UsageError("--sweep: no sweep named \"" + *o.sweep + "\" in " + db);
    write_results(std::cout, store.results(f), format);
    return 0;
  });
}

int resume_command(const std::string& db, const std::optional<std::string>& sweep, bool include_live_leases) {
  return guarded([&] {
    require_existing(db);
    Store store(db);
    const auto back = store.resume(sweep, include_live_leases);
    std::size_t with_checkpoint = 0;
    for (const auto& r : back) with_checkpoint += r.has_checkpoint;
    std::cout << back.size() << " jobs re-queued (" << with_checkpoint << " resume from a checkpoint)\n";
    return 0;
  });
}

int cancel_command(const std::string& db, const std::string& sweep) {
  return guarded([&] {
    require_existing(db);
    Store store(db);
    std::cout << store.cancel(sweep) << " jobs cancelled in sweep " << sweep << '\n';
    return 0;
  });
}

int extend_command(const std::string& db, const ExtendOptions& o) {
  return guarded([&] {
    if (!o.sweep && o.ids.empty()) throw UsageError("extend: give --sweep NAME or --id JOB_ID");
    require_existing(db);
    Store store(db);
    const std::int64_t n = store.extend(o.sweep, o.ids, o.rel_error, o.strain_max);
    std::cout << n << " finished jobs re-queued with run.rel_error " << fmt("%g", o.rel_error)
              << (o.strain_max ? ", run.strain_max at least " + fmt("%g", *o.strain_max) : std::string()) << '\n';
    return 0;
  });
}

}  // namespace rheo
