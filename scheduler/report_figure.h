#pragma once
// Plain data between the report's inputs (report_store.cpp, report_results.cpp),
// its selection of what to plot (report_figures.cpp) and its drawing
// (report_gnuplot.cpp).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/result.h"

namespace rheo::report {

// One finished job as the report sees it: the result and the job as run.
struct Point {
  std::string job_id;             // a pooled point: its runs' ids joined by '+'
  double phi = 0.0, rate = 0.0;
  int n = 0;                      // particles (job.n)
  std::uint64_t seed = 1;         // job.seed
  double mu = 1.0, k_t = 0.5, zeta = 0.1, gamma_n = 0.1, dt = 0.05;  // job.model, job.numerics.dt
  double k_n = 1.0;               // job.model.kn
  std::string from_file;          // job.init.from_file ("" : random preparation from the seed)
  std::string status = "converged";  // converged | planned_length | budget_exhausted (the result's)
  std::map<std::string, Estimate> observables;
  std::map<std::string, Function1D> functions;
  std::map<std::string, std::string> notes;  // e.g. why xi_v has no fit (xi_v_fit)
  std::string snapshot_png;       // the job's snapshot picture (PNG; SVG beside it), "" when none
  std::string result_json;        // the result as stored, copied to the report's data/ folder
  // The independent runs this point pools (scheduler/report_replicas.h), in
  // seed order; empty for a point of one run.
  std::vector<Point> runs;
  // Ended by its stopping rule (converged, or at the planned rule's length),
  // not cut short by a budget: drawn with closed symbols.
  bool ended_by_rule() const { return status == "converged" || status == "planned_length"; }
};

// What the report is drawn from: the points, and how many jobs of the sweep
// are in each state (store states, and done jobs split by result status).
struct Dataset {
  std::string source;                      // shown in the index: the DB file or the result files
  std::vector<Point> points;               // done jobs with a readable result, in (phi, rate) order
  std::map<std::string, std::size_t> counts;  // "converged", "planned_length", "budget_exhausted", "queued", "running", ...
  std::size_t unreadable = 0;              // done jobs whose result did not parse (left out)
};

// A point of a series with its standard errors (0: none known).
struct XY {
  double x = 0.0, x_err = 0.0, y = 0.0, y_err = 0.0;
  bool converged = true;  // false: drawn with an open symbol, named in the legend
  std::string job_id;     // the job it comes from (CSV)
};

struct Series {
  std::string label;   // legend text, gnuplot enhanced, e.g. "φ = 0.7935"
  std::string key;     // the series key printed in the CSV, ASCII: "phi=0.78;n=1000;mu=1" 
  int colour = 0;      // palette index: one per (phi, N, mu) group across all figures
  int marker = 0;      // 0 circle, 1 square, 2 triangle, 3 diamond (filled: converged, open: not)
  bool lines = true;   // connect the points
  std::vector<XY> xy;  // sorted by x
};

// A reference or fitted curve: power a x^b, exponential a exp(-x / b), or
// the constant a. Drawn across the whole x axis unless x_from < x_to.
struct Curve {
  enum class Kind { power, exponential, constant } kind = Kind::power;
  double a = 0.0, b = 1.0;
  double x_from = 0.0, x_to = 0.0;
  std::string label;   // "" : not in the legend
  int colour = -1;     // -1: black; else the palette index of its series
  int dash = 2;        // gnuplot dash type
  double eval(double x) const;
};

struct FigureData {
  std::string name;    // file stem: NAME.png, NAME.svg, NAME.csv
  std::string title;
  std::string x_label, y_label;    // with units
  std::string x_column, y_column;  // CSV headers, ASCII
  bool log_x = false, log_y = false;
  std::vector<Series> series;      // empty: the figure is skipped
  std::vector<Curve> curves;
  std::vector<std::string> notes;  // figure's own lines under the caption (gnuplot enhanced text)
  std::vector<std::string> caption;  // the dataset's caption lines, set by write_report
  std::string skip_reason;         // why, when series is empty
  std::size_t dropped = 0;         // points left out (non-positive on a log axis)
  std::size_t points() const;
  std::size_t unconverged() const;
};

struct FigureOutcome {
  std::string name, title;
  bool written = false;
  std::string skip_reason;          // set when !written
  std::vector<std::string> files;   // relative to the out dir: png, svg, csv
  std::size_t dropped = 0, points = 0, unconverged = 0;
};

}  // namespace rheo::report
