// `rheosweep`: the command researchers use (docs/cli.md is generated from
// these definitions: `rheosweep --help-markdown`). One short block per
// subcommand: it declares the options and calls one function that does the
// work (store_commands.h, serve.h, run_embedded.h, ...). Exit codes: 0 done,
// 2 bad input (a one-line reason on stderr, nothing written), 1 failure.

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/cli_support.h"
#include "scheduler/grid.h"
#include "scheduler/keygen.h"
#include "scheduler/plan_command.h"
#include "scheduler/report.h"
#include "scheduler/run_embedded.h"
#include "scheduler/serve.h"
#include "scheduler/store_commands.h"

namespace {

using rheo::GridArgs;

// CLI11 fills plain strings; an option given on the command line becomes a
// value, one left out stays empty.
std::optional<std::string> given(const CLI::Option* opt, const std::string& value) {
  return opt->count() ? std::optional<std::string>(value) : std::nullopt;
}

// The grid flags that submit and run share (scheduler/grid.h); read() gives
// what was given on the command line.
struct GridFlags {
  std::string sweep, phi, rate, seeds, grid;
  std::vector<std::string> set;
  const CLI::Option *o_sweep = nullptr, *o_phi = nullptr, *o_rate = nullptr, *o_seeds = nullptr, *o_grid = nullptr;

  GridArgs read() const {
    GridArgs g;
    g.grid_file = given(o_grid, grid);
    g.sweep = given(o_sweep, sweep);
    g.phi = given(o_phi, phi);
    g.rate = given(o_rate, rate);
    g.seeds = given(o_seeds, seeds);
    g.set = set;
    return g;
  }
};

// `grid_name` is "--grid" for submit and the positional "grid" for run.
void add_grid_flags(CLI::App* cmd, GridFlags& f, const char* grid_name) {
  f.o_grid = cmd->add_option(grid_name, f.grid, "grid file (JSON: sweep, phi, rate, seed, set)");
  f.o_sweep = cmd->add_option("--sweep", f.sweep, "sweep name");
  f.o_phi = cmd->add_option("--phi", f.phi, "packing fractions: 0.78,0.79 or 0.76:0.80:0.01");
  f.o_rate = cmd->add_option("--rate", f.rate, "shear rates: 1e-5,1e-4 or 1e-6:1e-3:7log");
  f.o_seeds = cmd->add_option("--seeds", f.seeds,
                              "independent runs of every point, one per seed: 21,22 or 21:28:1 (the report pools them)");
  cmd->add_option("--set", f.set, "job override key=value with a dotted key, e.g. run.strain_max=3")->take_all();
}

// Shared by submit and run: a property of the sweep, kept in the store, so
// `serve` and a later `run --sweep NAME` warm-start its jobs too.
// Shared by submit and run: a sweep is one set of settings unless asked.
void add_variant_flag(CLI::App* cmd, bool& flag) {
  cmd->add_flag("--variant", flag,
                "add jobs at (phi, rate) points the sweep already has, with other settings (a finite-size check, "
                "a frictionless reference); without it such a grid is refused");
}

void add_warm_start_flag(CLI::App* cmd, bool& flag) {
  cmd->add_flag("--warm-start", flag,
                "the sweep runs each phi from high to low rate, a job waiting for the next higher rate and "
                "starting from its final state (kept with the sweep)");
}

CLI::Option* add_db(CLI::App* cmd, std::string& db) {
  return cmd->add_option("--db", db, "SQLite file of the sweep service")->capture_default_str();
}

// ---- submit --------------------------------------------------------------
void add_submit(CLI::App& app, int& rc) {
  struct Args {
    std::string db = "rheosweep.db";
    GridFlags grid;
    bool warm_start = false;
    bool variant = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("submit", "Queue a phi x rate grid (jobs already in the store are not added again)");
  add_db(cmd, a->db);
  add_grid_flags(cmd, a->grid, "--grid");
  add_warm_start_flag(cmd, a->warm_start);
  add_variant_flag(cmd, a->variant);
  cmd->callback([a, &rc] { rc = rheo::submit_command(a->db, a->grid.read(), a->warm_start, a->variant); });
}

// ---- plan (scheduler/plan_command.h) ----------------------------------------
void add_plan(CLI::App& app, int& rc) {
  struct Args {
    std::string db;
    GridFlags grid;
    rheo::PlanOptions plan;
    double pooled_error = 0.0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("plan", "Predict a grid's cost before it runs: strain, steps, CPU time, makespan");
  auto* db = cmd->add_option("--db", a->db, "learn from the finished jobs of this store (read only)");
  add_grid_flags(cmd, a->grid, "--grid");
  cmd->add_option("--workers", a->plan.workers, "workers for the makespan")->capture_default_str();
  cmd->add_flag("--warm-start", a->plan.warm_start, "chain each phi from high to low rate, as submit --warm-start");
  cmd->add_option("--order", a->plan.order, "queue order: lpt (longest first) or rate")->capture_default_str();
  cmd->add_option("--format", a->plan.format, "table or json")->capture_default_str();
  auto* pooled = cmd->add_option("--pooled-error", a->pooled_error,
                                 "with --db: the runs a point's pooled sigma needs for this relative error, e.g. 0.02");
  cmd->callback([a, &rc, db, pooled] {
    rheo::PlanOptions o = a->plan;
    o.db = given(db, a->db);
    if (pooled->count()) o.pooled_error = a->pooled_error;
    rc = rheo::plan_command(a->grid.read(), o);
  });
}

// ---- status --------------------------------------------------------------
void add_status(CLI::App& app, int& rc) {
  struct Args {
    std::string db = "rheosweep.db", sweep, format = "text";
    std::size_t limit = 50;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "status", "Counts by state, running jobs with their progress (a silent worker marked), throughput and ETA");
  add_db(cmd, a->db);
  auto* sweep = cmd->add_option("--sweep", a->sweep, "only this sweep");
  cmd->add_option("--running", a->limit, "list at most this many running jobs")->capture_default_str();
  cmd->add_option("--format", a->format, "text, or json for scripts")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "the same as --format json");
  cmd->callback([a, &rc, sweep] {
    rheo::StatusOptions o;
    o.sweep = given(sweep, a->sweep);
    o.running_limit = a->limit;
    o.format = (a->json || a->format == "json") ? rheo::OutputFormat::json : rheo::OutputFormat::text;
    rc = rheo::status_command(a->db, o);
  });
}

// ---- results -------------------------------------------------------------
void add_results(CLI::App& app, int& rc) {
  struct Args {
    std::string db = "rheosweep.db", sweep, phi, rate, state, columns, format = "table";
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "results", "Jobs and their results: every observable with its error and n_eff, N, seed, mu, dt, provenance");
  add_db(cmd, a->db);
  auto* sweep = cmd->add_option("--sweep", a->sweep, "only this sweep");
  auto* phi = cmd->add_option("--phi", a->phi, "only this packing fraction, as printed (0.8), or a range LO:HI");
  auto* rate = cmd->add_option("--rate", a->rate,
                               "only this shear rate, as printed (relative 5e-4: 0.0003162), or a range 1e-4:1e-3");
  auto* state = cmd->add_option("--state", a->state, "only jobs in this state: queued, running, done, failed, cancelled");
  auto* columns = cmd->add_option("--columns", a->columns,
                                  "these columns in this order, e.g. phi,rate,sigma,sigma_err (names: the csv header)");
  cmd->add_option("--format", a->format, "table, csv or json")->capture_default_str();
  cmd->callback([a, &rc, sweep, phi, rate, state, columns] {
    rheo::ResultsOptions o;
    o.sweep = given(sweep, a->sweep);
    o.phi = given(phi, a->phi);
    o.rate = given(rate, a->rate);
    o.state = given(state, a->state);
    o.columns = given(columns, a->columns);
    o.format = a->format;
    rc = rheo::results_command(a->db, o);
  });
}

// ---- resume --------------------------------------------------------------
void add_resume(CLI::App& app, int& rc) {
  struct Args {
    std::string db = "rheosweep.db", sweep;
    bool running = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("resume", "Re-queue interrupted jobs: cancelled ones and expired leases");
  add_db(cmd, a->db);
  auto* sweep = cmd->add_option("--sweep", a->sweep, "only this sweep");
  cmd->add_flag("--running", a->running,
                "also re-queue running jobs whose lease still holds (only when no scheduler is serving them)");
  cmd->callback([a, &rc, sweep] { rc = rheo::resume_command(a->db, given(sweep, a->sweep), a->running); });
}

// ---- cancel --------------------------------------------------------------
void add_cancel(CLI::App& app, int& rc) {
  struct Args {
    std::string db = "rheosweep.db", sweep;
    std::vector<std::string> ids;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("cancel", "Stop a sweep's queued and running jobs, or single jobs by id");
  add_db(cmd, a->db);
  auto* sweep = cmd->add_option("--sweep", a->sweep, "every queued and running job of this sweep");
  cmd->add_option("--id", a->ids, "a job id (or a unique prefix of 6+ digits); repeatable");
  cmd->callback([a, &rc, sweep] { rc = rheo::cancel_command(a->db, given(sweep, a->sweep), a->ids); });
}

// ---- extend --------------------------------------------------------------
void add_extend(CLI::App& app, int& rc) {
  struct Args {
    std::string db = "rheosweep.db", sweep;
    std::vector<std::string> ids;
    double rel_error = 0.0, strain_max = 0.0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "extend", "Continue finished jobs from their final state to a tighter error target (same job ids)");
  add_db(cmd, a->db);
  auto* sweep = cmd->add_option("--sweep", a->sweep, "the sweep's finished jobs");
  cmd->add_option("--id", a->ids, "a job id (or a unique prefix of 6+ digits); repeatable");
  cmd->add_option("--rel-error", a->rel_error, "new run.rel_error, below the jobs' current one")->required();
  auto* strain = cmd->add_option("--strain-max", a->strain_max, "raise run.strain_max to at least this");
  cmd->callback([a, &rc, sweep, strain] {
    rheo::ExtendOptions o;
    o.sweep = given(sweep, a->sweep);
    o.ids = a->ids;
    o.rel_error = a->rel_error;
    if (strain->count()) o.strain_max = a->strain_max;
    rc = rheo::extend_command(a->db, o);
  });
}

// ---- serve (scheduler/serve.h) ---------------------------------------------
void add_serve(CLI::App& app, int& rc) {
  auto o = std::make_shared<rheo::ServeOptions>();
  auto* cmd = app.add_subcommand("serve", "The scheduler as a daemon: hands queued jobs to workers over ZeroMQ");
  add_db(cmd, o->db);
  cmd->add_option("--bind", o->bind, "endpoint: tcp://127.0.0.1:PORT, ipc://PATH; other tcp needs CURVE")
      ->capture_default_str();
  cmd->add_option("--lease", o->lease_s, "lease seconds, renewed by heartbeats")->capture_default_str();
  cmd->add_option("--curve-secret", o->curve_secret, "CURVE: the scheduler's secret key file (PREFIX.key)");
  cmd->add_option("--authorized-keys", o->authorized_keys, "CURVE: directory of authorised worker public keys");
  cmd->callback([o, &rc] { rc = rheo::serve_command(*o); });
}

// ---- run (scheduler/run_embedded.h) -------------------------------------------
void add_run(CLI::App& app, int& rc) {
  struct Args {
    GridFlags grid;
    rheo::RunOptions run;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "Run a sweep here: scheduler, one worker per core, progress, results");
  add_grid_flags(cmd, a->grid, "grid");
  add_db(cmd, a->run.db);
  cmd->add_option("--workers", a->run.workers, "worker processes (0: one per core)")->capture_default_str();
  cmd->add_option("--threads-per-job", a->run.threads_per_job,
                  "engine threads of each job, 0 .. 1024 (0: cores / workers, at least 1; same bits for every value)")
      ->capture_default_str();
  cmd->add_option("--checkpoint-interval", a->run.checkpoint_interval_s,
                  "at most this many seconds between checkpoints (shorter early in a job: docs/result.md)")
      ->capture_default_str();
  cmd->add_option("--worker-binary", a->run.worker_binary, "rheosweep-worker to spawn (default: next to rheosweep)");
  add_warm_start_flag(cmd, a->run.warm_start);
  add_variant_flag(cmd, a->run.variant);
  cmd->add_option("--order", a->run.order, "queue order within the sweep: lpt (longest predicted first) or rate")
      ->capture_default_str();
  cmd->callback([a, &rc] {
    try {
      rheo::check_db_location(a->run.db);
    } catch (const std::invalid_argument& e) {
      std::cerr << "rheosweep: " << e.what() << "\n";
      rc = 2;
      return;
    }
    rc = rheo::run_command(a->grid.read(), a->run);
  });
}

// ---- keygen (scheduler/keygen.h) ------------------------------------------------
void add_keygen(CLI::App& app, int& rc) {
  struct Args {
    std::string out;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("keygen", "Make a CURVE key pair: PREFIX.key (secret, 0600), PREFIX.pub (0644)");
  cmd->add_option("--out", a->out, "path prefix of the two files")->required();
  cmd->add_flag("--force", a->force, "overwrite existing files");
  cmd->callback([a, &rc] {
    try {
      const auto p = rheo::write_keypair(a->out, a->force);
      std::cout << p.secret_file << "\n" << p.public_file << "\n";
      rc = 0;
    } catch (const std::exception& e) {
      std::cerr << "rheosweep keygen: " << e.what() << "\n";
      rc = 2;
    }
  });
}

// ---- report (scheduler/report.h) ---------------------------------------------
void add_report(CLI::App& app, int& rc) {
  auto a = std::make_shared<rheo::report::CommandArgs>();
  auto o = std::make_shared<rheo::report::Options>();
  a->db = "rheosweep.db";
  auto* cmd = app.add_subcommand("report", "Figures of the paper's kind (PNG, SVG), CSV tables and index.html");
  add_db(cmd, a->db);
  auto* sweep = cmd->add_option("--sweep", a->sweep, "sweep name (with --from-results: the report's title)");
  cmd->add_option("--out", a->out, "output directory (created)")->required();
  auto* from = cmd->add_option("--from-results", a->from_results,
                               "result JSON files or directories of them, instead of the store "
                               "(e.g. a report's data/ folder)");
  cmd->add_option("--snapshots", a->snapshots, "folder of the jobs' snapshot pictures (default: DB.snapshots)");
  cmd->add_option("--gnuplot", o->gnuplot, "gnuplot binary")->capture_default_str();
  cmd->callback([a, o, sweep, from, &rc] {
    if (!sweep->count() && !from->count()) {
      std::cerr << "rheosweep report: --sweep is required (or --from-results FILES)\n";
      rc = 2;
      return;
    }
    rc = rheo::report::run_report_command(*a, *o);
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flow-curve sweeps of dense frictional suspensions (phi x shear rate)"};
  app.require_subcommand(1);
  int rc = 0;
  add_submit(app, rc);
  add_plan(app, rc);
  add_status(app, rc);
  add_results(app, rc);
  add_resume(app, rc);
  add_cancel(app, rc);
  add_extend(app, rc);
  add_serve(app, rc);
  add_run(app, rc);
  add_keygen(app, rc);
  add_report(app, rc);
  if (argc == 2 && std::string(argv[1]) == "--help-markdown") {
    std::cout << rheo::cli_markdown(app, "rheosweep");
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a malformed command line exits 2 with one
    // line, suggesting the closest subcommand or option to a misspelt one.
    return rheo::report_parse_error(app, e, "rheosweep", argc, argv);
  }
  return rc;
}
