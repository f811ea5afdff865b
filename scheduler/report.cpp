// write_report: the tables, the figures (through report_gnuplot.h), the
// report's own copy of the results and snapshot pictures (data/), and
// index.html.
#include "scheduler/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "scheduler/report_dt_check.h"
#include "scheduler/report_format.h"
#include "scheduler/report_gnuplot.h"
#include "scheduler/report_replicas.h"

namespace rheo::report {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path.string());
}

void copy_picture(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " + ec.message());
}

// The long-format table of one figure: series, job_id, x, x_err, y, y_err,
// converged (1: ended by the stopping rule, converged or planned_length).
std::string figure_csv(const FigureData& fig) {
  std::ostringstream s;
  s << "series,job_id," << fig.x_column << ',' << fig.x_column << "_err," << fig.y_column << ',' << fig.y_column
    << "_err,converged\n";
  for (const auto& series : fig.series)
    for (const auto& p : series.xy)
      s << series.key << ',' << p.job_id << ',' << shortest(p.x) << ',' << shortest(p.x_err) << ','
        << shortest(p.y) << ',' << shortest(p.y_err) << ',' << (p.converged ? 1 : 0) << "\n";
  return s.str();
}

// Every observable of every point: job_id, phi, rate, n, seed, mu, dt, status, NAME, NAME_err, ...
std::string results_csv(const std::vector<Point>& points) {
  std::set<std::string> names;
  for (const auto& p : points)
    for (const auto& [n, e] : p.observables) names.insert(n);
  std::ostringstream s;
  s << "job_id,phi,rate,n,seed,mu,dt,status";
  for (const auto& n : names) s << ',' << n << ',' << n << "_err";
  s << "\n";
  for (const auto& p : points) {
    s << p.job_id << ',' << shortest(p.phi) << ',' << shortest(p.rate) << ',' << p.n << ',' << p.seed << ','
      << shortest(p.mu) << ',' << shortest(p.dt) << ',' << p.status;
    for (const auto& n : names) {
      auto it = p.observables.find(n);
      if (it == p.observables.end()) s << ",,";
      else s << ',' << shortest(it->second.mean) << ',' << shortest(it->second.stderr_);
    }
    s << "\n";
  }
  return s.str();
}

std::string html_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Gnuplot enhanced text (k_t, Γ_{fric}, ξ_v^2, 10^{-6}) as HTML sub- and superscripts.
std::string enhanced_to_html(const std::string& in) {
  std::string out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if ((c == '_' || c == '^') && i + 1 < in.size()) {
      const char* tag = c == '_' ? "sub" : "sup";
      std::string arg;
      if (in[i + 1] == '{') {
        const auto end = in.find('}', i + 2);
        arg = in.substr(i + 2, end == std::string::npos ? std::string::npos : end - i - 2);
        i = end == std::string::npos ? in.size() : end;
      } else {
        // One character, UTF-8 aware.
        std::size_t len = 1;
        const unsigned char lead = static_cast<unsigned char>(in[i + 1]);
        if (lead >= 0xF0) len = 4;
        else if (lead >= 0xE0) len = 3;
        else if (lead >= 0xC0) len = 2;
        arg = in.substr(i + 1, len);
        i += len;
      }
      out += std::string("<") + tag + ">" + html_escape(arg) + "</" + tag + ">";
    } else {
      out += html_escape(std::string(1, c));
    }
  }
  return out;
}

template <typename T, typename F>
std::string distinct(const std::vector<Point>& points, F field) {
  std::set<T> values;
  for (const auto& p : points) values.insert(field(p));
  std::string s;
  for (const auto& v : values) {
    if (!s.empty()) s += ", ";
    if constexpr (std::is_same_v<T, int>) s += std::to_string(v);
    else s += shortest(v);
  }
  return s.empty() ? "-" : s;
}

struct SnapshotShown {
  const Point* point;
  std::string png, svg;  // relative to the out dir
};

// Up to this many runs the table lists each run's sigma; above, their range and median.
constexpr std::size_t kListRuns = 8;

// The runs' seeds (in seed order) with consecutive ones as ranges: "31-72", "1 3-5".
std::string seed_ranges(const std::vector<Point>& runs) {
  std::string out;
  for (std::size_t i = 0; i < runs.size();) {
    std::size_t j = i;
    while (j + 1 < runs.size() && runs[j + 1].seed == runs[j].seed + 1) ++j;
    out += (out.empty() ? "" : " ") + std::to_string(runs[i].seed);
    if (j > i) out += "-" + std::to_string(runs[j].seed);
    i = j + 1;
  }
  return out;
}

// The index's table of pooled points: sigma of every run, the pooled mean
// with both errors, and the chi-squared check (scheduler/report_replicas.h).
std::string replicas_html(const std::vector<Point>& pooled) {
  std::ostringstream h;
  h << "<section id=\"replicas\">\n<h2>Independent runs pooled</h2>\n"
    << "<p>Points with runs from several seeds are drawn as one: the mean over the runs, with the larger of two"
       " errors, the runs' own (internal) and their scatter (external). χ² compares the runs with their own"
       " error bars; p below " << shortest(kDisagreeP) << " means they disagree beyond them, and then only the"
       " scatter between runs measures the point. The dt bias bound is the dt rule's bound on the bias of σ at the"
       " runs' dt (docs/accuracy.md); where it is above the pooled error, a smaller dt is needed for what the runs"
       " resolve together (<a href=\"replicas.csv\">replicas.csv</a>: every observable).</p>\n<table>\n<tr><th>φ</th><th>γ̇</th><th>N</th><th>μ</th><th>dt</th><th>runs (seeds)</th>"
       "<th>σ of each run</th><th>σ pooled</th><th>internal</th><th>external</th><th>χ² / dof</th><th>p</th>"
       "<th>dt bias bound</th></tr>\n";
  for (const Point& p : pooled) {
    if (p.runs.size() < 2) continue;
    const std::vector<Estimate> sig = run_estimates(p.runs, "sigma");
    std::string each;
    for (const Estimate& e : sig) each += (each.empty() ? "" : ", ") + sci3(e.mean);
    if (sig.size() > kListRuns) {  // the range and the median instead of a long list
      std::vector<double> v;
      for (const Estimate& e : sig) v.push_back(e.mean);
      std::sort(v.begin(), v.end());
      const std::size_t k = v.size();
      const double median = k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
      each = sci3(v.front()) + " to " + sci3(v.back()) + ", median " + sci3(median);
    }
    h << "<tr><td>" << shortest(p.phi) << "</td><td class=\"nobr\">" << sci(p.rate) << "</td><td>" << p.n << "</td><td>"
      << shortest(p.mu) << "</td><td>" << sci3(p.dt) << "</td><td class=\"each\">" << p.runs.size() << " ("
      << seed_ranges(p.runs) << ")</td><td class=\"each\">" << each << "</td>";
    if (sig.empty()) {
      h << "<td colspan=\"6\">no run has σ</td></tr>\n";
      continue;
    }
    const Pooled q = pool_runs(sig);
    const double m = q.estimate.mean;
    h << "<td>" << sci3(m) << " ± " << sci3(q.estimate.stderr_) << "</td><td>" << percent(q.internal / m)
      << "</td><td>" << percent(q.external / m) << "</td><td>"
      << (std::isnan(q.chi2) ? std::string("n/a") : fixed(q.chi2, 1) + " / " + std::to_string(q.dof))
      << "</td><td" << (q.disagree() ? " class=\"skip\"" : "") << ">"
      << (std::isnan(q.p_value) ? std::string("n/a (a run without error)") : sci3(q.p_value))
      << (q.disagree() ? " (disagree)" : "") << "</td>";
    const double bound = dt_bias_bound(p);
    const bool above = bound > q.estimate.stderr_ / m;
    h << "<td" << (above ? " class=\"skip\"" : "") << ">" << percent(bound) << (above ? " (above the error)" : "")
      << "</td></tr>\n";
  }
  h << "</table>\n</section>\n";
  return h.str();
}

// The index's table of points run at two timesteps (scheduler/report_dt_check.h):
// sigma's measured difference from the smallest dt, unpaired and over the
// seeds run at both, beside the dt rule's bound.
std::string dt_checks_html(const std::vector<DtCheck>& checks, std::size_t left_out) {
  const auto signed_percent = [](double x) { return (x >= 0.0 ? "+" : "") + percent(x); };
  const auto runs = [](const Point& p) { return std::to_string(run_count(p)); };
  std::ostringstream h;
  h << "<section id=\"dt-checks\">\n<h2>dt checked against a smaller dt</h2>\n"
    << "<p>Points run at more than one timestep: σ at each dt against σ at the smallest, as the difference of"
       " the pooled means and, where the same seeds ran at both dt (the same preparations), as the mean of the"
       " differences seed by seed, with the larger of the pairs' own errors and their scatter. r is the"
       " correlation of the seeds' levels at the two dt: near 1, a seed's preparation sets its level and the"
       " pairs cancel it. The dt bias bound is the dt rule's (docs/accuracy.md); a difference well inside its"
       " error checks the dt only to that error (<a href=\"dt_checks.csv\">dt_checks.csv</a>: every"
       " observable; the bias bound is σ's on every row)."
    << (left_out ? " " + std::to_string(left_out) + (left_out == 1 ? " point" : " points") +
                       " left out: a run's dt changed on the way (a retry at a smaller dt, dt halved)."
                 : std::string())
    << "</p>\n<table>\n<tr><th>φ</th><th>γ̇</th><th>N</th><th>μ</th><th>dt (runs)</th>"
       "<th>against dt (runs)</th><th>σ difference</th><th>seeds at both</th><th>paired difference</th><th>r</th>"
       "<th>dt bias bound</th></tr>\n";
  for (const DtCheck& c : checks) {
    if (c.observable != "sigma") continue;
    const Point& p = *c.point;
    h << "<tr><td>" << shortest(p.phi) << "</td><td class=\"nobr\">" << sci(p.rate) << "</td><td>" << p.n
      << "</td><td>" << shortest(p.mu) << "</td><td>" << sci3(p.dt) << " (" << runs(p) << ")</td><td>"
      << sci3(c.reference->dt) << " (" << runs(*c.reference) << ")</td><td>"
      << (std::isnan(c.difference) ? std::string("n/a (σ = 0 at the smaller dt)")
                                   : signed_percent(c.difference) + " ± " + percent(c.difference_err))
      << "</td><td>" << c.paired << "</td><td>"
      << (std::isnan(c.paired_difference) ? std::string("n/a")
                                          : signed_percent(c.paired_difference) + " ± " + percent(c.paired_err))
      << "</td><td>" << (std::isnan(c.correlation) ? std::string("n/a") : fixed(c.correlation, 2)) << "</td><td>"
      << percent(c.bias_bound) << "</td></tr>\n";
  }
  h << "</table>\n</section>\n";
  return h.str();
}

std::string index_html(const std::string& sweep, const Dataset& data, const Summary& summary,
                       const std::vector<std::string>& caption, const std::vector<SnapshotShown>& snapshots,
                       const std::vector<Point>& pooled, const std::vector<DtCheck>& checks,
                       std::size_t dt_left_out) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>rheosweep report: " << html_escape(sweep) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1000px;margin:1em auto}"
       "figure{margin:2em 0}img{max-width:100%;border:1px solid #ccc}"
       ".skip{color:#a60}.caption{background:#f4f4f4;padding:.5em 1em}"
       ".snaps{display:flex;flex-wrap:wrap;gap:1em}.snaps figure{margin:0;width:300px}"
       "table{border-collapse:collapse;font-size:85%}td,th{padding:.2em .4em;border-bottom:1px solid #ddd;text-align:left;"
       "}td.each{min-width:9em}.nobr{white-space:nowrap}"
       "</style>\n</head>\n<body>\n"
    << "<h1>Sweep " << html_escape(sweep) << "</h1>\n<p>" << summary.points << " finished results";
  if (!data.source.empty()) h << " from <code>" << html_escape(data.source) << "</code>";
  if (summary.unreadable) h << "; " << summary.unreadable << " unreadable results left out";
  h << ". Tables:";
  for (const auto& t : summary.tables) h << " <a href=\"" << html_escape(t) << "\">" << html_escape(t) << "</a>";
  h << ". The results as JSON, with the snapshot pictures, are in <a href=\"data/\">data/</a>"
       " (<code>rheosweep report --from-results data/</code> draws this report again).</p>\n"
    << "<div class=\"caption\" id=\"caption\">\n";
  for (const auto& line : caption) h << "<p>" << enhanced_to_html(line) << "</p>\n";
  h << "<p>Filled symbols: ended by the stopping rule (converged, or at the planned rule's length; every run, for a"
       " point that pools several); open symbols: not converged (budget exhausted, target not met). Error bars are one standard error (autocorrelation-aware); ratio bars"
       " treat numerator and denominator as independent.</p>\n</div>\n";
  for (const auto& f : summary.figures) {
    h << "<figure id=\"" << html_escape(f.name) << "\">\n<h2>" << enhanced_to_html(f.title) << "</h2>\n";
    if (f.written) {
      h << "<img src=\"" << html_escape(f.name) << ".png\" alt=\"" << html_escape(f.title) << "\">\n"
        << "<figcaption>" << f.points << " points";
      if (f.unconverged) h << ", " << f.unconverged << " not converged (open symbols)";
      if (f.dropped) h << ", " << f.dropped << " non-positive points left out of the log axes";
      h << ". ";
      for (const auto& file : f.files)
        h << "<a href=\"" << html_escape(file) << "\">" << html_escape(file) << "</a> ";
      h << "</figcaption>\n";
    } else {
      h << "<p class=\"skip\">Skipped: " << html_escape(f.skip_reason) << ".</p>\n";
    }
    h << "</figure>\n";
  }
  if (has_replicas(pooled)) h << replicas_html(pooled);
  if (!checks.empty()) h << dt_checks_html(checks, dt_left_out);
  h << "<section id=\"snapshots\">\n<h2>Snapshots (as the paper's pictures of rotations and contacts)</h2>\n";
  if (snapshots.empty()) {
    h << "<p class=\"skip\">No snapshot pictures: no finished job has one (observable group snapshot; "
         "docs/report.md says where the report looks).</p>\n";
  } else {
    h << "<p>The last analysed configuration of each job asking for the snapshot group: disks coloured by"
         " δω (clockwise red, anticlockwise blue, small rotation grey), sticking contacts dark grey,"
         " sliding contacts orange, non-affine velocities green arrows (docs/analysis.md).</p>\n"
      << "<div class=\"snaps\">\n";
    for (const auto& s : snapshots) {
      const Point& p = *s.point;
      std::string label = "φ = " + shortest(p.phi) + ", γ̇ = " + sci(p.rate) + ", N = " + std::to_string(p.n) +
                          ", μ = " + shortest(p.mu) + (p.ended_by_rule() ? "" : " (not converged)");
      h << "<figure><a href=\"" << html_escape(s.png) << "\"><img src=\"" << html_escape(s.png) << "\" alt=\""
        << html_escape(label) << "\"></a><figcaption>" << html_escape(label);
      if (!s.svg.empty()) h << " <a href=\"" << html_escape(s.svg) << "\">svg</a>";
      h << "</figcaption></figure>\n";
    }
    h << "</div>\n";
  }
  h << "</section>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace

std::vector<std::string> caption_lines(const Dataset& data) {
  const auto& pts = data.points;
  std::vector<std::string> lines;
  lines.push_back("N = " + distinct<int>(pts, [](const Point& p) { return p.n; }) +
                  ";  μ = " + distinct<double>(pts, [](const Point& p) { return p.mu; }) +
                  ";  k_t = " + distinct<double>(pts, [](const Point& p) { return p.k_t; }) +
                  ";  ζ = " + distinct<double>(pts, [](const Point& p) { return p.zeta; }) +
                  ";  γ_n = " + distinct<double>(pts, [](const Point& p) { return p.gamma_n; }) +
                  ";  dt = " + distinct<double>(pts, [](const Point& p) { return p.dt; }) + " t_0");
  // Counts by state, the finished ones first.
  static const char* const kOrder[] = {"converged", "planned_length", "budget_exhausted", "unstable", "invalid",
                                       "queued",    "running",        "failed",           "cancelled"};
  std::string counts;
  std::size_t total = 0;
  auto add = [&](const std::string& state, std::size_t n) {
    std::string name = state;
    std::replace(name.begin(), name.end(), '_', ' ');
    counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + name;
    total += n;
  };
  for (const char* s : kOrder)
    if (auto it = data.counts.find(s); it != data.counts.end() && it->second) add(s, it->second);
  for (const auto& [s, n] : data.counts)
    if (n && std::find_if(std::begin(kOrder), std::end(kOrder), [&](const char* o) { return s == o; }) ==
                 std::end(kOrder))
      add(s, n);
  lines.push_back("jobs: " + std::to_string(total) + " (" + (counts.empty() ? "none" : counts) + ")");
  lines.push_back("units: d small diameter, k_n normal stiffness, t_0 = (ρd^2/k_n)^{1/2}, ρ areal mass density");
  return lines;
}

Summary write_report(const std::string& sweep, const Dataset& data, const std::string& out_dir,
                     const Options& options) {
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out / "gnuplot", ec);
  if (!ec) fs::create_directories(out / "data", ec);
  if (ec) throw std::runtime_error("--out: cannot create " + out_dir + ": " + ec.message());
  Summary summary;
  summary.points = data.points.size();
  summary.unreadable = data.unreadable;
  std::vector<std::string> caption = caption_lines(data);

  write_text(out / "results.csv", results_csv(data.points));
  summary.tables.push_back("results.csv");
  // The figures draw a point's independent runs as one (report_replicas.h).
  std::size_t left_out = 0;
  const std::vector<Point> pooled = pool_replicas(data.points, &left_out);
  if (left_out)
    caption.push_back(std::to_string(left_out) + (left_out == 1 ? " result" : " results") +
                      " left out of the figures: the same seed at the same point as a longer run (one trajectory)");
  // Tables written only for some sweeps: a folder reused for another sweep
  // keeps no stale copy.
  std::size_t dt_left_out = 0;
  const std::vector<DtCheck> checks = dt_checks(pooled, &dt_left_out);
  fs::remove(out / "dt_checks.csv", ec);
  fs::remove(out / "replicas.csv", ec);
  if (dt_left_out)
    caption.push_back(std::to_string(dt_left_out) + (dt_left_out == 1 ? " point" : " points") +
                      " not compared with the same point at another dt: a run's dt changed on the way (a retry at a"
                      " smaller dt, dt halved)");
  if (!checks.empty()) {
    write_text(out / "dt_checks.csv", dt_checks_csv(checks));
    summary.tables.push_back("dt_checks.csv");
  }
  if (has_replicas(pooled)) {
    write_text(out / "replicas.csv", replicas_csv(pooled));
    summary.tables.push_back("replicas.csv");
    std::size_t runs = 0, points = 0;
    for (const Point& p : pooled)
      if (p.runs.size() > 1) runs += p.runs.size(), ++points;
    caption.push_back("independent runs: " + std::to_string(runs) + " runs (seeds) drawn as " +
                      std::to_string(points) + (points == 1 ? " point" : " points") +
                      ", their mean with the larger of their own error and their scatter");
  }

  // The report's own copy of its inputs: every result as JSON, and the
  // snapshot pictures beside them under the name the worker gives them
  // (FILE.json, FILE.snapshot.png), so that --from-results data/ redraws it.
  std::vector<SnapshotShown> snapshots;
  for (const auto& p : data.points) {
    if (!p.result_json.empty()) write_text(out / "data" / (p.job_id + ".json"), p.result_json);
    if (p.snapshot_png.empty()) continue;
    const fs::path png = "data/" + p.job_id + ".snapshot.png", svg = "data/" + p.job_id + ".snapshot.svg";
    if (fs::absolute(p.snapshot_png) != fs::absolute(out / png)) copy_picture(p.snapshot_png, out / png);
    fs::path svg_from = fs::path(p.snapshot_png).replace_extension(".svg");
    const bool has_svg = fs::exists(svg_from);
    if (has_svg && fs::absolute(svg_from) != fs::absolute(out / svg)) copy_picture(svg_from, out / svg);
    snapshots.push_back({&p, png.string(), has_svg ? svg.string() : ""});
  }
  summary.snapshots = snapshots.size();

  for (auto& fig : build_figures(pooled)) {
    FigureOutcome o;
    o.name = fig.name;
    o.title = fig.title;
    o.dropped = fig.dropped;
    o.points = fig.points();
    o.unconverged = fig.unconverged();
    if (fig.series.empty()) {
      o.skip_reason = fig.skip_reason;
    } else {
      fig.caption = caption;
      write_text(out / (fig.name + ".csv"), figure_csv(fig));
      summary.tables.push_back(fig.name + ".csv");
      o.files = render_figure(fig, out_dir, options.gnuplot);
      o.files.push_back(fig.name + ".csv");
      o.written = true;
    }
    summary.figures.push_back(std::move(o));
  }
  write_text(out / "index.html", index_html(sweep, data, summary, caption, snapshots, pooled, checks, dt_left_out));
  return summary;
}

}  // namespace rheo::report
