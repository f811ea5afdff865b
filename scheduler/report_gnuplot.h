#pragma once
// Draws one report figure with gnuplot: writes gnuplot/NAME.dat (the series
// as gnuplot data blocks) and gnuplot/NAME.gp, and runs gnuplot once for
// NAME.png (pngcairo) and NAME.svg. No knowledge of results or the store.
// The folder dir/gnuplot must exist.

#include <string>
#include <vector>

#include "scheduler/report_figure.h"

namespace rheo::report {

// Returns the image files written, relative to dir. Throws std::runtime_error
// naming the figure and gnuplot's last error line when gnuplot fails.
std::vector<std::string> render_figure(const FigureData& figure, const std::string& dir,
                                       const std::string& gnuplot);

// A path or text as a gnuplot single-quoted string ('' escapes a quote).
std::string gnuplot_quote(const std::string& s);

}  // namespace rheo::report
