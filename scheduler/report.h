#pragma once
// `rheosweep report`: CSV tables and figures of the paper's kind (Maiti,
// Zippelius, Heussinger: every kind of figure it shows) from the finished results of one sweep,
// rendered with gnuplot as PNG and SVG, plus an index.html that shows them
// with the jobs' snapshot pictures (docs/report.md).
//
// The report reads results from the store (done jobs, full result JSON) or
// from result JSON files (the report's own data/ folder, or the files
// `rheosweep-worker run --out` writes); it never runs or changes a job.
// Figure data are plain series (report_figure.h), so the selection of what to
// plot (report_figures.cpp) is apart from the drawing (report_gnuplot.cpp).
//
// Figures (each skipped, with the reason in the index, when no result has
// its data); series per (phi, N, mu):
//   flow_curve      eta vs sigma, log-log, error bars
//   gamma_fric      Gamma_fric/Gamma vs rate
//   dv_xi           delta_v/rate vs xi_v, with delta_v = 1.7 xi_v gdot
//   dissipation_xi  Gamma_visc/(N gdot^2), Gamma_fric/(N gdot^2) vs xi_v,
//                   with xi^2 and xi^3 guides
//   z_sigma         z vs sigma
//   p_q_phi<phi>    P(q) per rate, one figure per (phi, N, mu)
//   dv_domega       delta_v/delta_omega vs rate, with 0.32 d
//   c_absomega      C_|omega|(x) at one rate, with the fitted exponentials
//   c_omega         C_omega(r) at the same kind of rate
//   loops_sigma     n_3/n_l vs sigma
//   snapshots       the jobs' own snapshot pictures, in index.html

#include <string>
#include <vector>

#include "scheduler/report_figure.h"

namespace rheo {

class Store;

namespace report {

struct Options {
  std::string gnuplot = "gnuplot";  // binary, looked up on PATH
};

struct Summary {
  std::size_t points = 0;            // finished results used
  std::size_t unreadable = 0;        // done jobs whose result JSON did not parse (skipped)
  std::size_t snapshots = 0;         // snapshot pictures copied and shown
  std::vector<FigureOutcome> figures;
  std::vector<std::string> tables;   // CSV files written, relative to the out dir
};

// The point a job's settings make, with no result yet: phi, rate, N, seed,
// model, dt and initial file (what pool_replicas groups by).
Point point_of_job(const JobSpec& job);

// One result JSON (docs/result.md) as a point; job_id empty: the job's
// identity (scheduler/job_identity.h) from the result's `job`. Throws
// std::runtime_error (or a JSON error) when the text is not a result.
Point point_from_result_json(const std::string& text, const std::string& job_id = "");

// Finished (done) results of `sweep` with the counts of every job of the
// sweep by state; snapshot pictures from snapshot_dir/JOB_ID.snapshot.png
// when that file exists. Throws StoreError for an unknown sweep.
// (report_store.cpp, the report's only use of the store.)
Dataset load_store(const Store& store, const std::string& sweep, const std::string& snapshot_dir);

// Results from files: each path a result JSON file (one object, an array of
// them, or one object per line), or a directory whose *.json files are read.
// The snapshot of FILE.json is FILE.snapshot.png beside it (what
// `rheosweep-worker run --out FILE.json` and the report's data/ folder
// hold), or JOB_ID.snapshot.png in the same directory. A job given twice
// counts once (the first). Throws
// std::runtime_error naming the file for one that is missing or not a result.
// (report_results.cpp)
Dataset load_result_files(const std::vector<std::string>& paths);

// Builds the figure series from the points (no I/O). (report_figures.cpp)
std::vector<FigureData> build_figures(const std::vector<Point>& points);

// The caption block of every figure and of index.html: parameters (N, mu,
// k_t, zeta, gamma_n, dt: every distinct value), job counts by state, units.
// Gnuplot enhanced text (k_t, γ_n). (report.cpp)
std::vector<std::string> caption_lines(const Dataset& data);

// Writes tables, figure data, gnuplot scripts, images, the results and
// snapshot pictures (data/) and index.html into out_dir (created). Throws
// std::runtime_error with a one-line reason when a file cannot be written or
// gnuplot fails.
Summary write_report(const std::string& sweep, const Dataset& data, const std::string& out_dir,
                     const Options& options = {});

// `rheosweep report` (report_command.cpp).
struct CommandArgs {
  std::string db, sweep, out;
  std::vector<std::string> from_results;  // instead of the store
  std::string snapshots;                  // store only; "" : DB.snapshots beside the DB
};
// Loads (store or files), writes, prints one line per figure (written or
// skipped, and why) and the index path. Returns the exit status (as every
// rheosweep command): 0 done; 2 bad input (no such DB file, unknown sweep,
// a result file missing or unreadable, --out not writable), 1 failure (a
// file not written, gnuplot failed), each with a one-line reason on stderr.
int run_report_command(const CommandArgs& args, const Options& options = {});

}  // namespace report
}  // namespace rheo
