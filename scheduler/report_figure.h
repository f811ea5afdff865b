#pragma once
// Plain data between the report's selection of what to plot (report.cpp) and
// its drawing (report_gnuplot.cpp).

#include <map>
#include <string>
#include <vector>

#include "common/result.h"

namespace rheo::report {

// One finished job as the report sees it.
struct Point {
  std::string job_id;
  double phi = 0.0, rate = 0.0;
  std::map<std::string, Estimate> observables;
  std::map<std::string, Function1D> functions;
  std::map<std::string, std::string> notes;  // e.g. why xi_v has no fit (xi_v_fit)
};

// A point of a series with its standard errors (0: none known).
struct XY {
  double x = 0.0, x_err = 0.0, y = 0.0, y_err = 0.0;
};

struct Series {
  std::string label;   // legend text, e.g. "φ = 0.7935"
  std::vector<XY> xy;  // sorted by x
};

struct FigureData {
  std::string name;    // file stem: NAME.png, NAME.svg, NAME.csv
  std::string title;
  std::string x_label, y_label;
  std::string x_column, y_column;  // CSV headers, ASCII
  std::string series_column;       // CSV header of the series key (phi or rate)
  std::vector<std::string> series_keys;  // one per series, printed in the CSV
  bool log_x = false, log_y = false;
  bool lines = true;                // connect the points of a series
  std::vector<Series> series;       // empty: the figure is skipped
  std::string skip_reason;          // why, when series is empty
  // An optional reference curve y = ref_slope * x (e.g. the paper's
  // delta_v = 1.7 xi_v gdot), drawn over the data range.
  double ref_slope = 0.0;
  std::string ref_label;
  std::size_t dropped = 0;          // points left out (non-positive on a log axis)
};

struct FigureOutcome {
  std::string name, title;
  bool written = false;
  std::string skip_reason;          // set when !written
  std::vector<std::string> files;   // relative to the out dir: png, svg, csv
  std::size_t dropped = 0;
};

}  // namespace rheo::report
