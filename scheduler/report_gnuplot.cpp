#include "scheduler/report_gnuplot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rheo::report {

namespace {

std::string num(double x) {
  // Shortest text that reads back to the same double (0.79, not 0.79000000000000004).
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

// gnuplot reads blocks separated by two blank lines as `index 0, 1, ...`.
std::string data_blocks(const FigureData& fig) {
  std::ostringstream s;
  s << "# " << fig.title << "\n# x,x_err,y,y_err; one block per series\n";
  for (const auto& series : fig.series) {
    s << "# " << series.label << "\n";
    for (const auto& p : series.xy)
      s << num(p.x) << ',' << num(p.x_err) << ',' << num(p.y) << ',' << num(p.y_err) << "\n";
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

// Tics of a log axis. Over two decades or more: powers of ten. Over less,
// gnuplot would label only the decades (often none in range), so the tics
// are listed: 1-2-5 steps, or every integer mantissa under one decade.
std::string log_tics(const char* axis, double lo, double hi) {
  std::ostringstream s;
  if (!(lo > 0.0) || hi >= 100.0 * lo) {
    s << "set format " << axis << " '10^{%L}'\n";
    return s.str();
  }
  const bool fine = hi < 10.0 * lo;
  const std::vector<double> mantissas =
      fine ? std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9} : std::vector<double>{1, 2, 5};
  // The axis reaches a little past the data (offsets): list tics there too.
  const double a = lo / 1.5, b = hi * 1.5;
  s << "set format " << axis << " '%g'\nset " << axis << "tics (";
  bool first = true;
  for (int e = static_cast<int>(std::floor(std::log10(a))); e <= static_cast<int>(std::ceil(std::log10(b))); ++e)
    for (double m : mantissas) {
      const double v = m * std::pow(10.0, e);
      if (v < a || v > b) continue;
      char text[32];
      std::snprintf(text, sizeof text, "%.6g", v);
      s << (first ? "" : ", ") << text;
      first = false;
    }
  s << ")\n";
  return s.str();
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

  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (const auto& s : fig.series)
    for (const auto& p : s.xy) {
      x_min = std::min(x_min, p.x);
      x_max = std::max(x_max, p.x);
      y_min = std::min(y_min, p.y);
      y_max = std::max(y_max, p.y);
    }

  std::ostringstream gp;
  gp << "# " << fig.title << " (written by rheosweep report)\n"
     << "set encoding utf8\nset datafile separator ','\n"
     << "set terminal pngcairo size 900,650 enhanced font 'Sans,12'\n"
     << "set output " << gnuplot_quote(base + ".png") << "\n"
     << "set title " << gnuplot_quote(fig.title) << "\n"
     << "set xlabel " << gnuplot_quote(fig.x_label) << "\n"
     << "set ylabel " << gnuplot_quote(fig.y_label) << "\n"
     << "set key outside right top\nset grid\nset bars small\n";
  if (fig.log_x) gp << "set logscale x\n" << log_tics("x", x_min, x_max);
  if (fig.log_y) gp << "set logscale y\n" << log_tics("y", y_min, y_max);
  // Axes end at the data (plus the offsets below), not at the next decade.
  gp << "set autoscale fix\n";
  // A single x value (one rate) would give gnuplot an empty x range.
  if (x_min == x_max) {
    double lo = fig.log_x ? x_min / 2 : x_min - std::max(1.0, std::abs(x_min)) * 0.5;
    double hi = fig.log_x ? x_max * 2 : x_max + std::max(1.0, std::abs(x_max)) * 0.5;
    gp << "set xrange [" << num(lo) << ":" << num(hi) << "]\n";
  } else {
    gp << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  }
  const std::string data = gnuplot_quote(aux + ".dat");
  gp << "plot ";
  for (std::size_t i = 0; i < fig.series.size(); ++i) {
    const int colour = static_cast<int>(i % 8) + 1;
    if (i) gp << ", \\\n     ";
    gp << data << " index " << i << " using 1:3:2:4 with xyerrorbars pt 7 ps 0.8 lc " << colour
       << " title " << gnuplot_quote(fig.series[i].label);
    if (fig.lines)
      gp << ", " << data << " index " << i << " using 1:3 with lines lc " << colour << " notitle";
  }
  if (fig.ref_slope != 0.0)
    gp << ", \\\n     [" << num(x_min) << ":" << num(x_max) << "] " << num(fig.ref_slope)
       << "*x with lines dt 2 lc rgb 'black' title " << gnuplot_quote(fig.ref_label);
  gp << "\n"
     << "set terminal svg size 900,650 enhanced dynamic font 'Sans,12'\n"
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
