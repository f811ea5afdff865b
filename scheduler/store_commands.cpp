#include "scheduler/store_commands.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "common/duration_text.h"
#include "common/job_json.h"
#include "common/protocol.h"
#include "scheduler/job_identity.h"
#include "scheduler/plan.h"
#include "scheduler/results_format.h"
#include "scheduler/store.h"

namespace rheo {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Bad input: one line, exit 2, nothing written.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

void require_existing(const std::string& db) {
  if (!fs::exists(db)) throw UsageError("--db " + db + ": no such database (submit creates one)");
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string jobs(std::int64_t n) { return std::to_string(n) + (n == 1 ? " job" : " jobs"); }

// Runs a command body with the exit-code contract of store_commands.h.
template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const StoreError& e) {
    // An unknown sweep or id is the user's; SQLite trouble is ours. Both are
    // one line, and nothing was committed either way.
    std::cerr << "rheosweep: " << e.what() << '\n';
    return std::string(e.what()).rfind("sqlite:", 0) == 0 ? 1 : 2;
  } catch (const std::invalid_argument& e) {
    // UsageError, JobError, GridError, a bad --columns or filter.
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rheosweep: " << e.what() << '\n';
    return 1;
  }
}

// Seconds without a word from a running job's worker after which status
// calls it silent: the protocol's own liveness rule (common/protocol.h).
constexpr double kSilentAfterS =
    protocol::kLiveness * std::chrono::duration<double>(protocol::kHeartbeatInterval).count();

// The first key path (dotted) where two job JSONs differ, with both values.
std::string first_difference(const json& a, const json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) return p;
      const std::string d = first_difference(a[k], b[k], p);
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a == b) return "";
  return path + " " + a.dump() + " there, " + b.dump() + " here";
}

}  // namespace

void check_db_location(const std::string& db) {
  const fs::path p(db);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw UsageError("--db " + db + ": directory " + dir.string() + " does not exist (create it first)");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw UsageError("--db " + db + ": directory " + dir.string() + " is not writable");
  if (fs::exists(p, ec)) {
    if (fs::is_directory(p, ec)) throw UsageError("--db " + db + ": is a directory, not a database file");
    if (::access(p.c_str(), R_OK | W_OK) != 0) throw UsageError("--db " + db + ": file is not writable");
  }
}

void require_sweep(const Store& store, const std::string& sweep) {
  if (store.has_sweep(sweep)) return;
  const auto all = store.sweeps();
  std::string known;
  for (std::size_t k = 0; k < all.size() && k < 10; ++k) known += (k ? ", " : "") + all[k];
  if (all.size() > 10) known += ", ...";
  throw StoreError("--sweep: no sweep named \"" + sweep + "\" in " + store.path() +
                   (all.empty() ? " (it has no sweeps yet)" : " (sweeps: " + known + ")"));
}

void refuse_changed_settings(const Store& store, const std::string& sweep, const std::vector<json>& specs) {
  if (!store.has_sweep(sweep)) return;
  // One sweep, one set of settings: a job at a (phi, rate) the sweep already
  // has, but with another id, was asked for with another --set. Another seed
  // alone is not another setting: it is one more independent run of the
  // point (--seeds), which the report pools. A point may hold several
  // settings already (--variant): a new seed of any of them is accepted.
  // Stored specs go through job_identity again, so that one stored by an
  // older binary, without a key added since, reads with today's defaults.
  const auto without_seed = [](json full) {
    full.erase("seed");
    return full;
  };
  ResultFilter f;
  f.sweep = sweep;
  std::map<std::pair<double, double>, std::vector<json>> have;  // (phi, rate) -> stored settings, seed left out
  std::set<std::string> have_ids;
  for (auto& r : store.results(f)) {
    have_ids.insert(r.job_id);
    have[{r.phi, r.rate}].push_back(without_seed(job_identity(json::parse(r.spec_json)).full));
  }
  for (const json& spec : specs) {
    const JobIdentity id = job_identity(spec);
    if (have_ids.count(id.id)) continue;
    const double phi = id.full.at("phi").get<double>(), rate = id.full.at("rate").get<double>();
    auto it = have.find({phi, rate});
    if (it == have.end()) continue;
    const json mine = without_seed(id.full);
    if (std::find(it->second.begin(), it->second.end(), mine) != it->second.end()) continue;
    throw JobError("sweep " + sweep + " already has a job at phi " + fmt("%g", phi) + ", rate " + fmt("%g", rate) +
                   " with other settings (" + first_difference(it->second.front(), mine) +
                   "); give these settings another --sweep name, or --variant to add them to this sweep on purpose");
  }
}

int submit_command(const std::string& db, const GridArgs& grid, bool warm_start, bool variant) {
  return guarded([&] {
    const SweepRequest req = build_sweep(grid);
    // Validate every job before the file is even opened, so a bad grid
    // leaves no trace (not even a new empty database).
    for (const auto& spec : req.specs) job_from_json(spec);
    check_db_location(db);
    Store store(db);
    if (!variant) refuse_changed_settings(store, req.sweep, req.specs);
    const SubmitCounts c = store.submit(req.sweep, req.specs, warm_start);
    std::cout << "sweep " << req.sweep << ": " << c.added << " added, " << c.existing << " existing ("
              << req.shape()
              << (store.warm_start(req.sweep) ? ", warm start" : "") << ")\n";
    return 0;
  });
}

namespace {

const char* speed_words(SpeedSource s) {
  switch (s) {
    case SpeedSource::finished_jobs: return "as finished jobs reported";
    case SpeedSource::running_jobs: return "as the running jobs report, none finished yet";
    case SpeedSource::prior: return "prior, no worker has reported yet";
  }
  return "";
}

struct RunningView {
  const JobRow* job;
  double silent_s, lease_left_s;
  bool silent() const { return silent_s > kSilentAfterS; }
};

json status_json(const std::string& db, const StatusOptions& o, const StatusReport& r, bool warm,
                 const std::vector<RunningView>& running) {
  json counts = json::object();
  std::int64_t total = 0;
  for (const auto& [s, n] : r.counts) counts[to_string(s)] = n, total += n;
  json j = {{"db", db},
            {"sweep", o.sweep ? json(*o.sweep) : json(nullptr)},
            {"total", total},
            {"counts", counts},
            {"remaining", r.counts.at(JobState::queued) + r.counts.at(JobState::running)},
            {"warm_start", warm},
            {"throughput",
             {{"jobs_per_hour", r.jobs_per_hour > 0 ? json(r.jobs_per_hour) : json(nullptr)},
              {"window_s", r.window_s},
              {"completed_in_window", r.completed_in_window},
              {"last_completion_ago_s",
               r.last_completion ? json(r.now - *r.last_completion) : json(nullptr)}}},
            {"eta_s", r.eta_s ? json(*r.eta_s) : json(nullptr)},
            {"running_total", r.running_total},
            {"silent_after_s", kSilentAfterS}};
  json list = json::array();
  for (const RunningView& v : running) {
    const JobRow& jr = *v.job;
    list.push_back({{"job_id", jr.id},
                    {"worker", jr.worker},
                    {"phi", jr.phi},
                    {"rate", jr.rate},
                    {"attempt", jr.attempt},
                    {"phase", jr.progress.phase},
                    {"strain", jr.progress.strain},
                    {"strain_target", jr.progress.strain_target},
                    {"rel_error", jr.progress.rel_error < 0 ? json(nullptr) : json(jr.progress.rel_error)},
                    {"steps", jr.progress.steps},
                    {"lease_left_s", v.lease_left_s},
                    {"last_heard_s", v.silent_s},
                    {"worker_silent", v.silent()}});
  }
  j["running"] = list;
  return j;
}

}  // namespace

int status_command(const std::string& db, const StatusOptions& o) {
  return guarded([&] {
    require_existing(db);
    Store store(db);
    if (o.sweep) require_sweep(store, *o.sweep);
    StatusReport r = store.status(o.sweep, o.running_limit);
    // The ETA is the cost model's (scheduler/plan.h): the predicted work left
    // played out on the running workers, at the speed workers reported. It
    // replaces the read model's jobs-left over throughput, in text and JSON.
    const std::int64_t left = r.counts.at(JobState::queued) + r.counts.at(JobState::running);
    const auto eta = left > 0 ? predict_eta(store, o.sweep) : std::nullopt;
    r.eta_s = eta ? std::optional<double>(eta->seconds) : std::nullopt;
    const bool warm = o.sweep && store.warm_start(*o.sweep);
    std::vector<RunningView> running;
    std::size_t silent = 0;
    for (const JobRow& j : r.running) {
      running.push_back({&j, std::max(0.0, r.now - j.updated), std::max(0.0, j.lease_deadline - r.now)});
      silent += running.back().silent();
    }
    if (o.format == OutputFormat::json) {
      std::cout << status_json(db, o, r, warm, running).dump(1) << '\n';
      return 0;
    }
    std::int64_t total = 0;
    for (const auto& [s, n] : r.counts) total += n;
    std::cout << (o.sweep ? "sweep " + *o.sweep : db) << ": " << jobs(total);
    for (const auto& [s, n] : r.counts) std::cout << "  " << to_string(s) << ' ' << n;
    std::cout << '\n';
    if (warm) std::cout << "warm start: each phi chain runs from high to low rate (a queued job may wait for its source)\n";
    const std::int64_t remaining = r.counts.at(JobState::queued) + r.counts.at(JobState::running);
    const bool all_silent = !running.empty() && silent == running.size() &&
                            static_cast<std::int64_t>(running.size()) == r.running_total;
    if (r.jobs_per_hour > 0.0)
      std::cout << "throughput: " << fmt("%.3g", r.jobs_per_hour) << " jobs/h from " << r.completed_in_window
                << " completions in the last " << duration_text(r.window_s) << " (latest "
                << duration_text(r.now - *r.last_completion) << " ago)\n";
    if (remaining == 0) {
      std::cout << "nothing left to run\n";
    } else if (all_silent) {
      std::cout << "ETA unknown for " << jobs(remaining) << ": every running job's worker is silent\n";
    } else if (eta.has_value()) {
      const Eta e = eta.value();  // a copy: GCC 12 misreads the optional's storage here (-Wmaybe-uninitialized)
      std::cout << "ETA " << duration_text(e.seconds) << " for " << jobs(remaining) << ": "
                << fmt("%.3g", e.particle_steps_left) << " particle-steps predicted on " << e.workers << " workers";
      if (e.own_speed_jobs >= remaining) {
        std::cout << ", each running job at the speed its worker reports (model from " << e.observations
                  << " finished jobs)\n";
      } else {
        if (e.own_speed_jobs > 0)
          std::cout << ", " << e.own_speed_jobs << " running at the speed their workers report, the rest";
        std::cout << " at " << fmt("%.3g", e.particle_steps_per_s) << " particle-steps/s each ("
                  << speed_words(e.speed_from) << "; model from " << e.observations << " finished jobs)\n";
      }
    } else {
      std::cout << "ETA unknown for " << jobs(remaining) << ": nothing is running (is a scheduler serving " << db
                << "?)\n";
    }
    if (silent > 0)
      std::cout << silent << " of " << running.size() << " running jobs listed have a silent worker "
                << "(nothing heard for over " << fmt("%.0f", kSilentAfterS) << " s); their leases expire "
                << "and the jobs go back to the queue unless the worker speaks again\n";
    if (!running.empty()) {
      std::cout << "running (" << running.size() << " of " << r.running_total << "):\n";
      std::printf("  %-12s  %-16s  %-8s  %-9s  %-10s  %-19s  %-9s  %s\n", "job", "worker", "phi", "rate", "phase",
                  "strain done/target", "rel.err", "worker");
      for (const RunningView& v : running) {
        const JobRow& j = *v.job;
        const std::string strain = fmt("%.3g", j.progress.strain) + " / " + fmt("%.3g", j.progress.strain_target);
        const std::string err = j.progress.rel_error < 0 ? "-" : fmt("%.3g", j.progress.rel_error);
        const std::string silent = duration_text(v.silent_s), lease = duration_text(v.lease_left_s);
        const std::string heard =
            v.silent() ? "silent for " + silent + ", lease expires in " + lease : "heard " + silent + " ago, lease " + lease;
        std::printf("  %-12s  %-16s  %-8.6g  %-9.4g  %-10s  %-19s  %-9s  %s\n", j.id.substr(0, 12).c_str(),
                    j.worker.substr(0, 16).c_str(), j.phi, j.rate, j.progress.phase.empty() ? "-" : j.progress.phase.c_str(),
                    strain.c_str(), err.c_str(), heard.c_str());
      }
      std::fflush(stdout);
    }
    return 0;
  });
}

int results_command(const std::string& db, const ResultsOptions& o) {
  return guarded([&] {
    const ResultsFormat format = results_format_from_string(o.format);
    ResultFilter f;
    f.sweep = o.sweep;
    std::optional<NumberFilter> phi, rate;
    if (o.phi) phi = parse_number_filter("--phi", *o.phi);
    if (o.rate) rate = parse_number_filter("--rate", *o.rate);
    if (o.state) {
      try {
        f.state = job_state_from_string(*o.state);
      } catch (const StoreError& e) {
        throw UsageError(std::string("--") + e.what());
      }
    }
    require_existing(db);
    Store store(db);
    if (o.sweep) require_sweep(store, *o.sweep);
    std::vector<ResultRow> rows;
    for (auto& r : store.results(f))
      if ((!phi || phi->matches(r.phi)) && (!rate || rate->matches(r.rate))) rows.push_back(std::move(r));
    ResultsTable table = results_table(rows);
    // A terminal table shows the headline columns; csv and json, the file
    // formats, everything. --columns (or --columns all) overrides both.
    const bool summary = !o.columns && format == ResultsFormat::table;
    if (o.columns) table = select_columns(table, *o.columns);
    else if (summary) table = select_columns(table, table_columns());
    write_results(std::cout, table, format);
    if (summary && !table.rows.empty())
      std::cout << "(every observable, its error and n_eff, N, seed, provenance: --format csv, or --columns all)\n";
    return 0;
  });
}

int resume_command(const std::string& db, const std::optional<std::string>& sweep, bool include_live_leases) {
  return guarded([&] {
    require_existing(db);
    Store store(db);
    if (sweep) require_sweep(store, *sweep);
    const auto back = store.resume(sweep, include_live_leases);
    std::size_t with_checkpoint = 0;
    for (const auto& r : back) with_checkpoint += r.has_checkpoint;
    std::cout << jobs(static_cast<std::int64_t>(back.size())) << " re-queued (" << with_checkpoint
              << " resume from a checkpoint)\n";
    return 0;
  });
}

int cancel_command(const std::string& db, const std::optional<std::string>& sweep,
                   const std::vector<std::string>& ids) {
  return guarded([&] {
    if (!sweep && ids.empty()) throw UsageError("cancel: give --sweep NAME or --id JOB_ID");
    require_existing(db);
    Store store(db);
    if (sweep) {
      require_sweep(store, *sweep);
      std::cout << jobs(store.cancel(*sweep)) << " cancelled in sweep " << *sweep << '\n';
    }
    if (!ids.empty()) std::cout << jobs(store.cancel_jobs(ids)) << " cancelled by id\n";
    return 0;
  });
}

int extend_command(const std::string& db, const ExtendOptions& o) {
  return guarded([&] {
    if (!o.sweep && o.ids.empty()) throw UsageError("extend: give --sweep NAME or --id JOB_ID");
    require_existing(db);
    Store store(db);
    if (o.sweep) require_sweep(store, *o.sweep);
    const std::int64_t n = store.extend(o.sweep, o.ids, o.rel_error, o.strain_max);
    std::cout << n << " finished " << (n == 1 ? "job" : "jobs") << " re-queued with run.rel_error "
              << fmt("%g", o.rel_error)
              << (o.strain_max ? ", run.strain_max at least " + fmt("%g", *o.strain_max) : std::string()) << '\n';
    return 0;
  });
}

}  // namespace rheo
