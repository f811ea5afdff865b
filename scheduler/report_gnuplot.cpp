#include "scheduler/report_gnuplot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "scheduler/report_format.h"

namespace rheo::report {

namespace {

std::string num(double x) { return shortest(x); }

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

// gnuplot reads blocks separated by two blank lines as `index 0, 1, ...`.
std::string data_blocks(const FigureData& fig) {
  std::ostringstream s;
  s << "# " << fig.title << "\n# x,x_err,y,y_err,converged; one block per series\n";
  for (const auto& series : fig.series) {
    s << "# " << series.label << "\n";
    for (const auto& p : series.xy)
      s << num(p.x) << ',' << num(p.x_err) << ',' << num(p.y) << ',' << num(p.y_err) << ',' << (p.converged ? 1 : 0)
        << "\n";
    s << "\n\n";
  }
  return s.str();
}

std::string last_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}

// Runs `gnuplot script` with its output in log; returns the exit status
// (127: not found).
int run_gnuplot(const std::string& gnuplot, const std::string& script, const std::string& log) {
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    execlp(gnuplot.c_str(), gnuplot.c_str(), script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// Tics of a log axis over [lo, hi] (the final range). Over three decades or
// more: powers of ten. Over less, gnuplot would label only the decades (often
// none in range), so the tics are listed: the coarsest mantissa set that
// gives at least three in range, so
// labels do not run into each other (1; 1-2-5; 1-2-3-5; 1-1.5-2-3-4-5-7).
std::string log_tics(const char* axis, double lo, double hi) {
  std::ostringstream s;
  if (hi >= 1000.0 * lo) {
    s << "set format " << axis << " '10^{%L}'\n";
    return s.str();
  }
  // The finest set keeps neighbouring tics 0.097 decades apart (4 to 5), so
  // that on the narrowest axis (0.6 decades) labels do not touch.
  const std::vector<std::vector<double>> sets = {{1}, {1, 2, 5}, {1, 2, 3, 5}, {1, 1.5, 2, 3, 4, 5, 7}};
  std::vector<double> tics;
  for (const auto& mantissas : sets) {
    tics.clear();
    for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= static_cast<int>(std::ceil(std::log10(hi)));
         ++e)
      for (double m : mantissas) {
        const double v = m * std::pow(10.0, e);
        if (v >= lo && v <= hi) tics.push_back(v);
      }
    if (tics.size() >= 3) break;
  }
  s << "set format " << axis << " '%g'\nset " << axis << "tics (";
  for (std::size_t i = 0; i < tics.size(); ++i) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", tics[i]);
    s << (i ? ", " : "") << text;
  }
  s << ")\n";
  return s.str();
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v, bool log) {
    if (!std::isfinite(v) || (log && v <= 0.0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// The axis range: the data (with error bars) plus margins, never empty. A
// log axis spans at least 0.6 decades, a linear one at least 10 % of its
// largest value (or 1 around zero), so one point reads as well as fifty.
Range padded(Range r, bool log) {
  if (r.empty()) r = log ? Range{1.0, 1.0} : Range{0.0, 0.0};
  if (log) {
    const double a = std::log10(r.lo), b = std::log10(r.hi), span = b - a;
    const double m = std::max(0.06 * span, (0.6 - span) / 2);
    return {std::pow(10.0, a - m), std::pow(10.0, b + m)};
  }
  const double span = r.hi - r.lo, big = std::max(std::abs(r.lo), std::abs(r.hi));
  const double min_span = big > 0.0 ? 0.1 * big : 1.0;
  const double m = std::max(0.06 * span, (min_span - span) / 2);
  return {r.lo - m, r.hi + m};
}

// Line colours by palette index: distinct, saturated, readable on white.
const char* colour_of(int index) {
  static const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                         "#e377c2", "#17becf", "#bcbd22", "#0b3d91", "#b8860b", "#006400"};
  constexpr int n = sizeof kPalette / sizeof kPalette[0];
  return index < 0 ? "#000000" : kPalette[index % n];
}

// gnuplot point types: filled and open circle, square, triangle, diamond.
int point_type(int marker, bool filled) {
  static const int kFilled[] = {7, 5, 9, 13}, kOpen[] = {6, 4, 8, 12};
  return (filled ? kFilled : kOpen)[marker % 4];
}

std::string curve_expression(const Curve& c) {
  switch (c.kind) {
    case Curve::Kind::power: return num(c.a) + "*x**" + num(c.b);
    case Curve::Kind::exponential: return num(c.a) + "*exp(-x/" + num(c.b) + ")";
    case Curve::Kind::constant: return num(c.a);
  }
  return "0";
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

std::vector<std::string> render_figure(const FigureData& fig, const std::string& dir,
                                       const std::string& gnuplot) {
  // Images next to index.html; the data blocks, script and log in gnuplot/,
  // so a reader can re-run or restyle a figure by hand.
  const std::string base = dir + "/" + fig.name;
  const std::string aux = dir + "/gnuplot/" + fig.name;
  write_file(aux + ".dat", data_blocks(fig));

  Range xr, yr;
  for (const auto& s : fig.series)
    for (const auto& p : s.xy) {
      xr.add(p.x, fig.log_x);
      xr.add(p.x - p.x_err, fig.log_x);
      xr.add(p.x + p.x_err, fig.log_x);
      yr.add(p.y, fig.log_y);
      yr.add(p.y - p.y_err, fig.log_y);
      yr.add(p.y + p.y_err, fig.log_y);
    }
  const Range x = padded(xr, fig.log_x);
  // Curves count where they cross the data's x range, so that a guide line
  // is on the figure however few the points.
  const Range data_x = xr.empty() ? x : xr;
  for (const auto& c : fig.curves) {
    const double from = c.x_from < c.x_to ? std::max(c.x_from, data_x.lo) : data_x.lo;
    const double to = c.x_from < c.x_to ? std::min(c.x_to, data_x.hi) : data_x.hi;
    for (int k = 0; k <= 32 && from <= to; ++k) {
      const double t = k / 32.0;
      const double xv = fig.log_x ? from * std::pow(to / from, t) : from + (to - from) * t;
      yr.add(c.eval(xv), fig.log_y);
    }
  }
  const Range y = padded(yr, fig.log_y);

  // The caption block under the plot: the dataset's lines, the figure's own.
  std::vector<std::string> caption = fig.caption;
  caption.insert(caption.end(), fig.notes.begin(), fig.notes.end());
  std::string count =
      "this figure: " + std::to_string(fig.points()) + (fig.points() == 1 ? " point" : " points");
  if (fig.unconverged()) count += ", " + std::to_string(fig.unconverged()) + " not converged (open symbols)";
  if (fig.dropped) count += ", " + std::to_string(fig.dropped) + " non-positive left out of a log axis";
  caption.push_back(count);
  const int line_px = 18, width = 1100;
  const int height = 620 + line_px * static_cast<int>(caption.size());

  std::ostringstream gp;
  gp << "# " << fig.title << " (written by rheosweep report)\n"
     << "set encoding utf8\nset datafile separator ','\n"
     << "set terminal pngcairo size " << width << "," << height << " enhanced font 'Sans,12'\n"
     << "set output " << gnuplot_quote(base + ".png") << "\n"
     << "set title " << gnuplot_quote(fig.title) << "\n"
     << "set xlabel " << gnuplot_quote(fig.x_label) << "\n"
     << "set ylabel " << gnuplot_quote(fig.y_label) << "\n"
     << "set key outside right top spacing 1.1 font ',10'\nset rmargin at screen 0.66\n"
     << "set grid\nset bars small\nset samples 400\n"
     << "set bmargin at screen " << num(static_cast<double>(line_px * (caption.size() + 3) + 10) / height) << "\n";
  for (std::size_t i = 0; i < caption.size(); ++i)
    gp << "set label " << i + 1 << " " << gnuplot_quote(caption[i]) << " at screen 0.01, screen "
       << num(static_cast<double>(line_px * (caption.size() - i) - 6) / height) << " left font 'Sans,10'\n";
  if (fig.log_x) gp << "set logscale x\n" << log_tics("x", x.lo, x.hi);
  if (fig.log_y) gp << "set logscale y\n" << log_tics("y", y.lo, y.hi);
  gp << "set xrange [" << num(x.lo) << ":" << num(x.hi) << "]\n"
     << "set yrange [" << num(y.lo) << ":" << num(y.hi) << "]\n";

  const std::string data = gnuplot_quote(aux + ".dat");
  std::vector<std::string> plots;
  bool any_open = false;
  for (std::size_t i = 0; i < fig.series.size(); ++i) {
    const Series& s = fig.series[i];
    const std::string lc = std::string(" lc rgb '") + colour_of(s.colour) + "'";
    const std::string block = data + " index " + std::to_string(i);
    if (s.lines) plots.push_back(block + " using 1:3 with lines" + lc + " notitle");
    // Column 5: 1 converged (filled symbol), 0 not (open symbol).
    plots.push_back(block + " using 1:(column(5) > 0.5 ? $3 : NaN):2:4 with xyerrorbars pt " +
                    std::to_string(point_type(s.marker, true)) + " ps 0.9" + lc + " title " +
                    gnuplot_quote(s.label));
    bool open = false;
    for (const auto& p : s.xy) open = open || !p.converged;
    if (open)
      plots.push_back(block + " using 1:(column(5) > 0.5 ? NaN : $3):2:4 with xyerrorbars pt " +
                      std::to_string(point_type(s.marker, false)) + " ps 1.1" + lc + " notitle");
    any_open = any_open || open;
  }
  for (const auto& c : fig.curves) {
    std::string range;
    if (c.x_from < c.x_to) range = "[" + num(c.x_from) + ":" + num(c.x_to) + "] ";
    plots.push_back(range + curve_expression(c) + " with lines dt " + std::to_string(c.dash) + " lw 1.5 lc rgb '" +
                    (c.colour < 0 ? "#000000" : colour_of(c.colour)) + "' " +
                    (c.label.empty() ? "notitle" : "title " + gnuplot_quote(c.label)));
  }
  if (any_open)
    plots.push_back("NaN with points pt 6 ps 1.1 lc rgb '#000000' title 'open: not converged (budget exhausted)'");
  gp << "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) gp << (i ? ", \\\n     " : "") << plots[i];
  gp << "\n"
     << "set terminal svg size " << width << "," << height << " enhanced dynamic font 'Sans,12'\n"
     << "set output " << gnuplot_quote(base + ".svg") << "\n"
     << "replot\nunset output\n";
  write_file(aux + ".gp", gp.str());

  const std::string log = aux + ".log";
  const int rc = run_gnuplot(gnuplot, aux + ".gp", log);
  if (rc == 127)
    throw std::runtime_error("cannot run '" + gnuplot + "' (install gnuplot-nox: deploy/install-deps.sh)");
  if (rc != 0)
    throw std::runtime_error("gnuplot failed on gnuplot/" + fig.name + ".gp (exit " + std::to_string(rc) +
                             "): " + last_line(log));
  return {fig.name + ".png", fig.name + ".svg"};
}

}  // namespace rheo::report
