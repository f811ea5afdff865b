#include "scheduler/report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "scheduler/report_gnuplot.h"

namespace rheo::report {

namespace {

namespace fs = std::filesystem;

// Result names (groups flow, contacts, dissipation, velocities, and
// correlations, connectivity, loops).
constexpr const char* kSigma = "sigma";
constexpr const char* kEta = "eta";
constexpr const char* kZ = "z";
constexpr const char* kGammaTotal = "gamma_total";  // Gamma = sigma gdot L^2
constexpr const char* kGammaFric = "gamma_fric";    // Gamma - Gamma_visc (the paper's)
constexpr const char* kN3OverNl = "n3_over_nl";
constexpr const char* kN3 = "n3";
constexpr const char* kNLoops = "n_loops";
constexpr const char* kDeltaV = "delta_v";
constexpr const char* kXiV = "xi_v";
constexpr const char* kPq = "P_q";
// Paper: delta_v ~ 1.7 xi_v gdot (docs/model.md "What the paper reports").
constexpr double kPaperDvXiSlope = 1.7;

std::optional<Estimate> get(const Point& p, const char* name) {
  auto it = p.observables.find(name);
  if (it == p.observables.end() || !std::isfinite(it->second.mean)) return std::nullopt;
  return it->second;
}

// a / b with first-order error propagation, treating the errors of a and b
// as independent. For Gamma_fric/Gamma the two are positively correlated, so
// this overstates the error: the bars are an upper bound, not an estimate.
std::optional<Estimate> ratio(const std::optional<Estimate>& a, const std::optional<Estimate>& b) {
  if (!a || !b || b->mean == 0.0) return std::nullopt;
  Estimate r;
  r.mean = a->mean / b->mean;
  const double ra = a->mean != 0.0 ? a->stderr_ / a->mean : 0.0;
  const double rb = b->stderr_ / b->mean;
  r.stderr_ = std::abs(r.mean) * std::sqrt(ra * ra + rb * rb);
  r.n_eff = std::min(a->n_eff, b->n_eff);
  return r;
}

// eta = sigma / gdot when the result has no eta of its own.
std::optional<Estimate> eta_of(const Point& p) {
  if (auto e = get(p, kEta)) return e;
  auto s = get(p, kSigma);
  if (!s || p.rate <= 0.0) return std::nullopt;
  return Estimate{s->mean / p.rate, s->stderr_ / p.rate, s->n_eff};
}

std::optional<Estimate> n3_over_nl_of(const Point& p) {
  if (auto e = get(p, kN3OverNl)) return e;
  return ratio(get(p, kN3), get(p, kNLoops));
}

std::string short_num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

using Getter = std::function<std::optional<Estimate>(const Point&)>;

// One series per phi of (x(point), y(point)); points missing either are left
// out; on a log axis non-positive values are left out and counted.
FigureData per_phi(FigureData fig, const std::vector<Point>& points, const Getter& x, const Getter& y,
                   const std::string& missing) {
  std::map<double, Series> by_phi;
  for (const auto& p : points) {
    auto xv = x(p), yv = y(p);
    if (!xv || !yv) continue;
    if ((fig.log_x && xv->mean <= 0.0) || (fig.log_y && yv->mean <= 0.0)) {
      ++fig.dropped;
      continue;
    }
    Series& s = by_phi[p.phi];
    s.label = "φ = " + short_num(p.phi);
    s.xy.push_back({xv->mean, xv->stderr_, yv->mean, yv->stderr_});
  }
  for (auto& [phi, s] : by_phi) {
    std::sort(s.xy.begin(), s.xy.end(), [](const XY& a, const XY& b) { return a.x < b.x; });
    fig.series_keys.push_back(short_num(phi));
    fig.series.push_back(std::move(s));
  }
  fig.series_column = "phi";
  if (fig.series.empty())
    fig.skip_reason = fig.dropped ? "every result with " + missing + " has a non-positive value on a log axis"
                                  : "no finished result has " + missing;
  return fig;
}

// A skipped figure says why a result lacks the quantity when the result
// itself says so (e.g. notes.xi_v_fit: "no fit: fewer than 3 bins ...").
FigureData with_note(FigureData fig, const std::vector<Point>& points, const char* note) {
  if (!fig.series.empty()) return fig;
  for (const auto& p : points) {
    auto it = p.notes.find(note);
    if (it == p.notes.end()) continue;
    fig.skip_reason += "; the result at phi " + short_num(p.phi) + ", rate " + short_num(p.rate) + " says " +
                       note + ": " + it->second;
    break;
  }
  return fig;
}

Getter obs(const char* name) {
  return [name](const Point& p) { return get(p, name); };
}
Getter rate_of() {
  return [](const Point& p) { return std::optional<Estimate>(Estimate{p.rate, 0.0, 0.0}); };
}

// P(q) per rate, one figure per phi (the paper's Fig. 7 is one phi).
std::vector<FigureData> p_q_figures(const std::vector<Point>& points) {
  std::map<double, std::map<double, const Function1D*>> by_phi;
  for (const auto& p : points) {
    auto it = p.functions.find(kPq);
    if (it == p.functions.end() || it->second.x.empty()) continue;
    by_phi[p.phi][p.rate] = &it->second;
  }
  std::vector<FigureData> out;
  for (const auto& [phi, by_rate] : by_phi) {
    FigureData fig;
    fig.name = "p_q_phi" + short_num(phi);
    fig.title = "P(q) of the coarse-grained contact number, φ = " + short_num(phi);
    fig.x_label = "q (mean z within distance 3)";
    fig.y_label = "P(q)";
    fig.x_column = "q";
    fig.y_column = "P_q";
    fig.series_column = "rate";
    for (const auto& [rate, f] : by_rate) {
      Series s;
      s.label = "γ̇ = " + short_num(rate);
      for (std::size_t i = 0; i < f->x.size() && i < f->value.size(); ++i)
        s.xy.push_back({f->x[i], 0.0, f->value[i], i < f->err.size() ? f->err[i] : 0.0});
      fig.series_keys.push_back(short_num(rate));
      fig.series.push_back(std::move(s));
    }
    out.push_back(std::move(fig));
  }
  if (out.empty()) {
    FigureData fig;
    fig.name = "p_q";
    fig.title = "P(q) of the coarse-grained contact number";
    fig.skip_reason = "no finished result has the function P_q (observable group connectivity)";
    out.push_back(std::move(fig));
  }
  return out;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path.string());
}

std::string csv_num(double x) {
  // Shortest text that reads back to the same double (0.79, not 0.79000000000000004).
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// The long-format table of one figure: series key, x, x_err, y, y_err.
std::string figure_csv(const FigureData& fig) {
  std::ostringstream s;
  s << fig.series_column << ',' << fig.x_column << ',' << fig.x_column << "_err," << fig.y_column << ','
    << fig.y_column << "_err\n";
  for (std::size_t i = 0; i < fig.series.size(); ++i)
    for (const auto& p : fig.series[i].xy)
      s << fig.series_keys[i] << ',' << csv_num(p.x) << ',' << csv_num(p.x_err) << ',' << csv_num(p.y) << ','
        << csv_num(p.y_err) << "\n";
  return s.str();
}

// Every observable of every point: job_id, phi, rate, NAME, NAME_err, ...
std::string results_csv(const std::vector<Point>& points) {
  std::set<std::string> names;
  for (const auto& p : points)
    for (const auto& [n, e] : p.observables) names.insert(n);
  std::ostringstream s;
  s << "job_id,phi,rate";
  for (const auto& n : names) s << ',' << n << ',' << n << "_err";
  s << "\n";
  for (const auto& p : points) {
    s << p.job_id << ',' << csv_num(p.phi) << ',' << csv_num(p.rate);
    for (const auto& n : names) {
      auto it = p.observables.find(n);
      if (it == p.observables.end()) s << ",,";
      else s << ',' << csv_num(it->second.mean) << ',' << csv_num(it->second.stderr_);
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

std::string index_html(const std::string& sweep, const Summary& summary, const Options& options) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>rheosweep report: " << html_escape(sweep) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:960px;margin:1em auto}"
       "figure{margin:2em 0}img{max-width:100%;border:1px solid #ccc}"
       ".skip{color:#a60}</style>\n</head>\n<body>\n"
    << "<h1>Sweep " << html_escape(sweep) << "</h1>\n<p>" << summary.points << " finished results";
  if (!options.db_label.empty()) h << " from <code>" << html_escape(options.db_label) << "</code>";
  if (summary.unreadable) h << "; " << summary.unreadable << " unreadable results left out";
  h << ". Tables:";
  for (const auto& t : summary.tables) h << " <a href=\"" << html_escape(t) << "\">" << html_escape(t) << "</a>";
  h << ". Error bars are one standard error (autocorrelation-aware); ratio bars"
       " treat numerator and denominator as independent.</p>\n";
  for (const auto& f : summary.figures) {
    h << "<figure id=\"" << html_escape(f.name) << "\">\n<h2>" << html_escape(f.title) << "</h2>\n";
    if (f.written) {
      h << "<img src=\"" << html_escape(f.name) << ".png\" alt=\"" << html_escape(f.title) << "\">\n"
        << "<figcaption>";
      for (const auto& file : f.files)
        h << "<a href=\"" << html_escape(file) << "\">" << html_escape(file) << "</a> ";
      if (f.dropped) h << "(" << f.dropped << " non-positive points left out of the log axes)";
      h << "</figcaption>\n";
    } else {
      h << "<p class=\"skip\">Skipped: " << html_escape(f.skip_reason) << ".</p>\n";
    }
    h << "</figure>\n";
  }
  h << "</body>\n</html>\n";
  return h.str();
}

}  // namespace

std::vector<FigureData> build_figures(const std::vector<Point>& points) {
  std::vector<FigureData> figs;
  {
    FigureData f;
    f.name = "flow_curve";
    f.title = "Flow curves: viscosity against shear stress";
    f.x_label = "σ (k_n / d)";
    f.y_label = "η = σ / γ̇";
    f.x_column = "sigma";
    f.y_column = "eta";
    f.log_x = f.log_y = true;
    figs.push_back(per_phi(f, points, obs(kSigma), eta_of, "sigma"));
  }
  {
    FigureData f;
    f.name = "gamma_fric";
    f.title = "Frictional share of the dissipation";
    f.x_label = "γ̇";
    f.y_label = "Γ_{fric} / Γ";
    f.x_column = "rate";
    f.y_column = "gamma_fric_over_gamma";
    f.log_x = true;
    figs.push_back(per_phi(f, points, rate_of(),
                           [](const Point& p) { return ratio(get(p, kGammaFric), get(p, kGammaTotal)); },
                           "both gamma_fric and gamma_total (group dissipation)"));
  }
  {
    FigureData f;
    f.name = "z_sigma";
    f.title = "Contact number against shear stress";
    f.x_label = "σ (k_n / d)";
    f.y_label = "z";
    f.x_column = "sigma";
    f.y_column = "z";
    f.log_x = true;
    figs.push_back(per_phi(f, points, obs(kSigma), obs(kZ), "both sigma and z (groups flow, contacts)"));
  }
  {
    FigureData f;
    f.name = "loops_sigma";
    f.title = "Share of 3-loops in the contact network";
    f.x_label = "σ (k_n / d)";
    f.y_label = "n_3 / n_l";
    f.x_column = "sigma";
    f.y_column = "n3_over_nl";
    f.log_x = true;
    figs.push_back(per_phi(f, points, obs(kSigma), n3_over_nl_of, "both sigma and n3_over_nl (group loops)"));
  }
  {
    FigureData f;
    f.name = "dv_xi";
    f.title = "Velocity fluctuations against the correlation length";
    f.x_label = "ξ_v (d)";
    f.y_label = "δv / γ̇";
    f.x_column = "xi_v";
    f.y_column = "delta_v_over_rate";
    f.log_x = f.log_y = true;
    f.lines = false;
    f.ref_slope = kPaperDvXiSlope;
    f.ref_label = "paper: δv = 1.7 ξ_v γ̇";
    auto dv_over_rate = [](const Point& p) -> std::optional<Estimate> {
      auto dv = get(p, kDeltaV);
      if (!dv || p.rate <= 0.0) return std::nullopt;
      return Estimate{dv->mean / p.rate, dv->stderr_ / p.rate, dv->n_eff};
    };
    figs.push_back(with_note(per_phi(f, points, obs(kXiV), dv_over_rate,
                                     "both delta_v and xi_v (groups velocities, correlations)"),
                             points, "xi_v_fit"));
  }
  for (auto& f : p_q_figures(points)) figs.push_back(std::move(f));
  return figs;
}

Summary write_report(const std::string& sweep, const std::vector<Point>& points, const std::string& out_dir,
                     const Options& options) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "gnuplot", ec);
  if (ec) throw std::runtime_error("--out: cannot create " + out_dir + ": " + ec.message());
  Summary summary;
  summary.points = points.size();

  write_text(fs::path(out_dir) / "results.csv", results_csv(points));
  summary.tables.push_back("results.csv");

  for (const auto& fig : build_figures(points)) {
    FigureOutcome o;
    o.name = fig.name;
    o.title = fig.title;
    o.dropped = fig.dropped;
    if (fig.series.empty()) {
      o.skip_reason = fig.skip_reason;
    } else {
      write_text(fs::path(out_dir) / (fig.name + ".csv"), figure_csv(fig));
      summary.tables.push_back(fig.name + ".csv");
      o.files = render_figure(fig, out_dir, options.gnuplot);
      o.files.push_back(fig.name + ".csv");
      o.written = true;
    }
    summary.figures.push_back(std::move(o));
  }
  write_text(fs::path(out_dir) / "index.html", index_html(sweep, summary, options));
  return summary;
}

}  // namespace rheo::report
