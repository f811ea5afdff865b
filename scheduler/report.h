#pragma once
// `rheosweep report`: CSV tables and figures of the paper's kind (Maiti,
// Zippelius, Heussinger, Figs. 1-9) from the finished results of one sweep,
// rendered with gnuplot as PNG and SVG, plus an index.html that shows them.
//
// The report reads results through the store (done jobs, full result JSON);
// it never runs or changes a job. Figure data are plain series (report_figure.h)
// so the selection of what to plot is apart from the drawing.
//
// Figures (each skipped, with the reason in the index, when no result has
// its data):
//   flow_curve      eta vs sigma per phi, log-log, error bars       (Fig. 1)
//   gamma_fric      Gamma_fric/Gamma vs rate per phi                (Fig. 4)
//   z_sigma         z vs sigma per phi                               (Fig. 6)
//   loops_sigma     n_3/n_l vs sigma per phi                         (Fig. 9)
//   dv_xi           delta_v/rate vs xi_v, with delta_v = 1.7 xi_v gdot (Fig. 5)
//   p_q_phi<phi>    P(q) per rate, one figure per phi                (Fig. 7)

#include <string>
#include <vector>

#include "scheduler/report_figure.h"

namespace rheo {

class Store;

namespace report {

struct Options {
  std::string gnuplot = "gnuplot";  // binary, looked up on PATH
  std::string db_label;             // shown in the index (the DB file)
};

struct Summary {
  std::size_t points = 0;            // finished results used
  std::size_t unreadable = 0;        // done jobs whose result JSON did not parse (skipped)
  std::vector<FigureOutcome> figures;
  std::vector<std::string> tables;   // CSV files written, relative to the out dir
};

// Finished (done) results of `sweep`, in (phi, rate) order. Throws StoreError
// for an unknown sweep. (report_store.cpp, the report's only use of the store.)
std::vector<Point> load_points(const Store& store, const std::string& sweep, std::size_t* unreadable);

// Builds the figure series from the points (no I/O).
std::vector<FigureData> build_figures(const std::vector<Point>& points);

// Writes tables, figure data, gnuplot scripts, images and index.html into
// out_dir (created). Throws std::runtime_error with a one-line reason when a
// file cannot be written or gnuplot fails.
Summary write_report(const std::string& sweep, const std::vector<Point>& points,
                     const std::string& out_dir, const Options& options = {});

// `rheosweep report --sweep NAME --out DIR [--db FILE]` (report_command.cpp):
// opens the store (the file must exist), loads, writes, prints one line per
// figure (written or skipped, and why) and the index path. Returns the exit
// status (as every rheosweep command): 0 done; 2 bad input (no such DB file,
// unknown sweep), 1 failure (a file not written, gnuplot failed), each with a
// one-line reason on stderr.
int run_report_command(const std::string& db_path, const std::string& sweep, const std::string& out_dir,
                       const Options& options = {});

}  // namespace report
}  // namespace rheo
