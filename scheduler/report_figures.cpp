// What the report plots: build_figures turns finished points into figure
// series (report_figure.h). No I/O; the drawing is report_gnuplot.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <set>
#include <tuple>

#include "scheduler/report.h"
#include "scheduler/report_format.h"

namespace rheo::report {

namespace {

// Result names (docs/result.md, docs/analysis.md).
constexpr const char* kSigma = "sigma";
constexpr const char* kEta = "eta";
constexpr const char* kZ = "z";
constexpr const char* kGammaTotal = "gamma_total";  // Gamma = sigma gdot L^2
constexpr const char* kGammaFric = "gamma_fric";    // Gamma - Gamma_visc (the paper's)
constexpr const char* kGammaVisc = "gamma_visc";
constexpr const char* kN3OverNl = "n3_over_nl";
constexpr const char* kN3 = "n3";
constexpr const char* kNLoops = "n_loops";
constexpr const char* kDeltaV = "delta_v";
constexpr const char* kDeltaOmega = "delta_omega";
constexpr const char* kDvOverDomega = "dv_over_domega";
constexpr const char* kXiV = "xi_v";
constexpr const char* kXiOmega = "xi_omega";
constexpr const char* kPq = "P_q";
constexpr const char* kCAbsOmega = "C_absomega";
// The correlation figures are drawn at the lowest rate that this many groups
// share, as the paper's C_|omega|(x): four phi at its lowest rate, 1e-6.
constexpr std::size_t kCorrelationGroups = 4;
constexpr const char* kCOmega = "C_omega";
// The paper's own lines (Maiti, Zippelius, Heussinger):
// delta_v ~ 1.7 xi_v gdot, delta_v / delta_omega ~ 0.32 d.
constexpr double kPaperDvXiSlope = 1.7;
constexpr double kPaperDvOverDomega = 0.32;

// Axis units (docs/model.md "Units and particles": d = 1, k_n = 1, areal
// mass density rho = 1, t_0 = sqrt(rho d^2 / k_n)). In 2D a stress is a
// force per length, as k_n is: sigma in k_n; eta = sigma / gdot in k_n t_0.
constexpr const char* kSigmaLabel = "σ (k_n)";
constexpr const char* kRateLabel = "γ̇ (1/t_0)";
constexpr const char* kXiVLabel = "ξ_v (d)";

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

std::optional<Estimate> scaled(const std::optional<Estimate>& e, double by) {
  if (!e || !(by > 0.0)) return std::nullopt;
  return Estimate{e->mean / by, e->stderr_ / by, e->n_eff};
}

// eta = sigma / gdot when the result has no eta of its own.
std::optional<Estimate> eta_of(const Point& p) {
  if (auto e = get(p, kEta)) return e;
  return scaled(get(p, kSigma), p.rate);
}

std::optional<Estimate> n3_over_nl_of(const Point& p) {
  if (auto e = get(p, kN3OverNl)) return e;
  return ratio(get(p, kN3), get(p, kNLoops));
}

std::optional<Estimate> dv_over_domega_of(const Point& p) {
  if (auto e = get(p, kDvOverDomega)) return e;
  return ratio(get(p, kDeltaV), get(p, kDeltaOmega));
}

// Gamma_i / (N gdot^2), the paper's normalisation.
std::function<std::optional<Estimate>(const Point&)> per_particle_rate2(const char* name) {
  return [name](const Point& p) { return scaled(get(p, name), p.n * p.rate * p.rate); };
}

using Getter = std::function<std::optional<Estimate>(const Point&)>;

Getter obs(const char* name) {
  return [name](const Point& p) { return get(p, name); };
}
Getter rate_of() {
  return [](const Point& p) { return std::optional<Estimate>(Estimate{p.rate, 0.0, 0.0}); };
}

// Series are keyed by (phi, N, mu): a sweep may hold N = 2500 and N = 1000
// jobs at one phi and a frictionless reference. Labels name N and mu only
// when the points hold more than one value of them; every phi is printed
// with the same decimals (0.780, 0.800; 0.7700 ... 0.7935).
using GroupKey = std::tuple<double, int, double>;
GroupKey group_of(const Point& p) { return {p.phi, p.n, p.mu}; }

class Groups {
 public:
  explicit Groups(const std::vector<Point>& points) {
    std::vector<double> phis;
    std::set<int> ns;
    std::set<double> mus;
    for (const auto& p : points) {
      keys_.push_back(group_of(p));
      phis.push_back(p.phi);
      ns.insert(p.n);
      mus.insert(p.mu);
    }
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    phi_decimals_ = common_decimals(phis, 3, 5);
    show_n_ = ns.size() > 1;
    show_mu_ = mus.size() > 1;
  }
  int colour(const GroupKey& k) const {
    return static_cast<int>(std::lower_bound(keys_.begin(), keys_.end(), k) - keys_.begin());
  }
  std::string phi_text(double phi) const { return fixed(phi, phi_decimals_); }
  std::string label(const GroupKey& k) const {
    std::string s = "φ = " + phi_text(std::get<0>(k));
    if (show_n_) s += ", N = " + std::to_string(std::get<1>(k));
    if (show_mu_) s += ", μ = " + shortest(std::get<2>(k));
    return s;
  }
  std::string key(const GroupKey& k) const {
    return "phi=" + shortest(std::get<0>(k)) + ";n=" + std::to_string(std::get<1>(k)) +
           ";mu=" + shortest(std::get<2>(k));
  }

 private:
  std::vector<GroupKey> keys_;
  int phi_decimals_ = 3;
  bool show_n_ = false, show_mu_ = false;
};

// Adds one series per (phi, N, mu) group of (x(point), y(point)); points
// missing either are left out; on a log axis non-positive values are left
// out and counted. Returns the number of points added.
std::size_t add_per_group(FigureData& fig, const std::vector<Point>& points, const Groups& groups, const Getter& x,
                          const Getter& y, int marker = 0, const std::string& suffix = "", bool lines = true) {
  std::map<GroupKey, Series> by_group;
  std::size_t added = 0;
  for (const auto& p : points) {
    auto xv = x(p), yv = y(p);
    if (!xv || !yv) continue;
    if ((fig.log_x && xv->mean <= 0.0) || (fig.log_y && yv->mean <= 0.0)) {
      ++fig.dropped;
      continue;
    }
    const GroupKey k = group_of(p);
    Series& s = by_group[k];
    s.label = groups.label(k) + suffix;
    s.key = groups.key(k);
    s.colour = groups.colour(k);
    s.marker = marker;
    s.lines = lines;
    s.xy.push_back({xv->mean, xv->stderr_, yv->mean, yv->stderr_, p.ended_by_rule(), p.job_id});
    ++added;
  }
  for (auto& [k, s] : by_group) {
    std::sort(s.xy.begin(), s.xy.end(), [](const XY& a, const XY& b) { return a.x < b.x; });
    fig.series.push_back(std::move(s));
  }
  return added;
}

void set_skip_reason(FigureData& fig, const std::string& missing) {
  if (!fig.series.empty()) return;
  fig.skip_reason = fig.dropped ? "every result with " + missing + " has a non-positive value on a log axis"
                                : "no finished result has " + missing;
}

// A skipped figure says why a result lacks the quantity when the result
// itself says so (e.g. notes.xi_v_fit: "no fit: fewer than 3 bins ...").
void add_note_reason(FigureData& fig, const std::vector<Point>& points, const char* note) {
  if (!fig.series.empty()) return;
  for (const auto& p : points) {
    auto it = p.notes.find(note);
    if (it == p.notes.end()) continue;
    fig.skip_reason += "; the result at phi " + shortest(p.phi) + ", rate " + shortest(p.rate) + " says " + note +
                       ": " + it->second;
    break;
  }
}

FigureData per_group(FigureData fig, const std::vector<Point>& points, const Groups& groups, const Getter& x,
                     const Getter& y, const std::string& missing, bool lines = true) {
  add_per_group(fig, points, groups, x, y, 0, "", lines);
  set_skip_reason(fig, missing);
  return fig;
}

// y = c x^power through the points of the series with `marker`: c is the
// geometric mean of y / x^power (a guide to the eye for the slope).
std::optional<Curve> power_guide(const FigureData& fig, int marker, double power, const std::string& label,
                                 int dash) {
  double sum = 0.0;
  int count = 0;
  for (const auto& s : fig.series)
    if (s.marker == marker)
      for (const auto& p : s.xy)
        if (p.x > 0.0 && p.y > 0.0) {
          sum += std::log(p.y) - power * std::log(p.x);
          ++count;
        }
  if (count == 0) return std::nullopt;
  Curve c;
  c.kind = Curve::Kind::power;
  c.a = std::exp(sum / count);
  c.b = power;
  c.label = label;
  c.dash = dash;
  return c;
}

Series function_series(const Function1D& f, const Point& p, std::string label, std::string key, int colour,
                       bool positive_only, std::size_t* dropped) {
  Series s;
  s.label = std::move(label);
  s.key = std::move(key);
  s.colour = colour;
  for (std::size_t i = 0; i < f.x.size() && i < f.value.size(); ++i) {
    if (positive_only && f.value[i] <= 0.0) {
      ++*dropped;
      continue;
    }
    s.xy.push_back({f.x[i], 0.0, f.value[i], i < f.err.size() ? f.err[i] : 0.0, p.ended_by_rule(), p.job_id});
  }
  return s;
}

const Function1D* function_of(const Point& p, const char* name) {
  auto it = p.functions.find(name);
  return it == p.functions.end() || it->second.x.empty() ? nullptr : &it->second;
}

// P(q) per rate, one figure per (phi, N, mu) group (the paper's is phi =
// 0.7935 at five rates).
std::vector<FigureData> p_q_figures(const std::vector<Point>& points, const Groups& groups) {
  std::map<GroupKey, std::vector<const Point*>> by_group;
  for (const auto& p : points)
    if (function_of(p, kPq)) by_group[group_of(p)].push_back(&p);
  std::vector<FigureData> out;
  for (auto& [k, pts] : by_group) {
    std::stable_sort(pts.begin(), pts.end(), [](const Point* a, const Point* b) { return a->rate < b->rate; });
    FigureData fig;
    const auto& [phi, n, mu] = k;
    fig.name = "p_q_phi" + shortest(phi);
    // The name says N and mu only when another group shares the phi.
    for (const auto& [other, unused] : by_group)
      if (other != k && std::get<0>(other) == phi) {
        fig.name += "_n" + std::to_string(n) + "_mu" + shortest(mu);
        break;
      }
    fig.title = "P(q) of the coarse-grained contact number, " + groups.label(k);
    fig.x_label = "q (mean z within distance 3 d)";
    fig.y_label = "P(q) (probability density in q)";
    fig.x_column = "q";
    fig.y_column = "P_q";
    int colour = 0;
    for (const Point* p : pts)
      fig.series.push_back(function_series(*function_of(*p, kPq), *p, "γ̇ = " + power_of_ten(p->rate),
                                           "rate=" + shortest(p->rate), colour++, false, &fig.dropped));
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

// The rate at which the most (phi, N, mu) groups have the function `name`
// (the lowest such rate on a tie: the paper's are at 1e-6).
std::optional<double> common_rate(const std::vector<Point>& points, const char* name) {
  std::map<double, std::set<GroupKey>> groups_at;
  for (const auto& p : points)
    if (function_of(p, name)) groups_at[p.rate].insert(group_of(p));
  std::size_t most = 0;
  for (const auto& [rate, g] : groups_at) most = std::max(most, g.size());
  // The lowest rate with at least kCorrelationGroups groups (or with the most,
  // where no rate has that many).
  const std::size_t enough = std::min(most, kCorrelationGroups);
  for (const auto& [rate, g] : groups_at)
    if (g.size() >= enough) return rate;  // enough >= 1 whenever a rate is listed
  return std::nullopt;
}

// The amplitude of the fitted exp(-x / xi) over the fit window the result
// names (notes.NAME_fit: "... over x in [A, B] ..."): the weighted mean of
// ln C + x / xi over those bins, weights (C / err)^2 as in the fit
// (worker/analysis/correlations.h). The result stores xi, not the amplitude.
std::optional<Curve> exponential_fit(const Point& p, const Function1D& f, double xi, const char* note,
                                     int colour) {
  double from = 1.0, to = 1e300;
  if (auto it = p.notes.find(note); it != p.notes.end()) {
    const auto at = it->second.find('[');
    if (at == std::string::npos || std::sscanf(it->second.c_str() + at, "[%lf, %lf]", &from, &to) != 2)
      return std::nullopt;
  }
  double sw = 0.0, swy = 0.0, x_max = 0.0;
  for (std::size_t i = 0; i < f.x.size() && i < f.value.size(); ++i) {
    x_max = std::max(x_max, f.x[i]);
    if (f.x[i] < from - 1e-6 || f.x[i] > to + 1e-6 || f.value[i] <= 0.0) continue;
    const double e = i < f.err.size() ? f.err[i] : 0.0;
    const double w = e > 0.0 ? std::pow(f.value[i] / e, 2) : 1.0;
    sw += w;
    swy += w * (std::log(f.value[i]) + f.x[i] / xi);
  }
  if (sw <= 0.0) return std::nullopt;
  Curve c;
  c.kind = Curve::Kind::exponential;
  c.a = std::exp(swy / sw);
  c.b = xi;
  c.x_from = from;
  c.x_to = x_max;
  c.colour = colour;
  c.dash = 2;
  return c;
}

// C_|omega|(x) or C_omega(r) at one rate, one
// series per (phi, N, mu) group.
FigureData correlation_figure(const std::vector<Point>& points, const Groups& groups, const char* function,
                              bool with_fit) {
  FigureData fig;
  const bool abs = std::string(function) == kCAbsOmega;
  fig.name = abs ? "c_absomega" : "c_omega";
  fig.x_column = abs ? "x" : "r";
  fig.y_column = function;
  fig.x_label = abs ? "x (d), along the flow within a layer" : "r (d)";
  fig.y_label = abs ? "C_{|ω|}(x) / ⟨δ|ω|^2⟩" : "C_ω(r) / ⟨δω^2⟩";
  const auto rate = common_rate(points, function);
  fig.title = abs ? "Correlation of |ω| along the flow" : "Correlation of the spins against distance";
  if (!rate) {
    fig.skip_reason = std::string("no finished result has the function ") + function +
                      " (observable group correlations)";
    return fig;
  }
  fig.title += ", γ̇ = " + power_of_ten(*rate);
  bool labelled = false;
  for (const auto& p : points) {
    const Function1D* f = function_of(p, function);
    if (!f || p.rate != *rate) continue;
    const GroupKey k = group_of(p);
    Series s = function_series(*f, p, groups.label(k), groups.key(k), groups.colour(k), false, &fig.dropped);
    s.lines = true;
    fig.series.push_back(std::move(s));
    if (!with_fit) continue;
    const auto xi = get(p, kXiOmega);
    if (!xi || !(xi->mean > 0.0)) continue;
    if (auto c = exponential_fit(p, *f, xi->mean, "xi_omega_fit", groups.colour(k))) {
      if (!labelled) c->label = "fits A e^{-x/ξ_ω} (dashed)";
      labelled = true;
      fig.curves.push_back(*c);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s: ξ_ω = %.3g ± %.2g d", groups.label(k).c_str(), xi->mean, xi->stderr_);
      fig.notes.push_back(buf);
    }
  }
  fig.curves.push_back({Curve::Kind::constant, 0.0, 0.0, 0.0, 0.0, "", -1, 1});
  return fig;
}

}  // namespace

double Curve::eval(double x) const {
  switch (kind) {
    case Kind::power: return a * std::pow(x, b);
    case Kind::exponential: return a * std::exp(-x / b);
    case Kind::constant: return a;
  }
  return a;
}

std::size_t FigureData::points() const {
  std::size_t n = 0;
  for (const auto& s : series) n += s.xy.size();
  return n;
}

std::size_t FigureData::unconverged() const {
  std::size_t n = 0;
  for (const auto& s : series)
    for (const auto& p : s.xy) n += p.converged ? 0 : 1;
  return n;
}

std::vector<FigureData> build_figures(const std::vector<Point>& points) {
  const Groups groups(points);
  std::vector<FigureData> figs;
  {
    FigureData f;
    f.name = "flow_curve";
    f.title = "Flow curves: viscosity against shear stress";
    f.x_label = kSigmaLabel;
    f.y_label = "η = σ / γ̇ (k_n t_0)";
    f.x_column = "sigma";
    f.y_column = "eta";
    f.log_x = f.log_y = true;
    figs.push_back(per_group(f, points, groups, obs(kSigma), eta_of, "sigma"));
  }
  {
    FigureData f;
    f.name = "gamma_fric";
    f.title = "Frictional share of the dissipation";
    f.x_label = kRateLabel;
    f.y_label = "Γ_{fric} / Γ (dimensionless)";
    f.x_column = "rate";
    f.y_column = "gamma_fric_over_gamma";
    f.log_x = true;
    figs.push_back(per_group(f, points, groups, rate_of(),
                             [](const Point& p) { return ratio(get(p, kGammaFric), get(p, kGammaTotal)); },
                             "both gamma_fric and gamma_total (group dissipation)"));
  }
  {
    FigureData f;
    f.name = "dv_xi";
    f.title = "Velocity fluctuations against the correlation length";
    f.x_label = kXiVLabel;
    f.y_label = "δv / γ̇ (d)";
    f.x_column = "xi_v";
    f.y_column = "delta_v_over_rate";
    f.log_x = f.log_y = true;
    auto dv_over_rate = [](const Point& p) { return scaled(get(p, kDeltaV), p.rate); };
    add_per_group(f, points, groups, obs(kXiV), dv_over_rate, 0, "", false);
    f.curves.push_back({Curve::Kind::power, kPaperDvXiSlope, 1.0, 0.0, 0.0, "paper: δv = 1.7 ξ_v γ̇", -1, 2});
    set_skip_reason(f, "both delta_v and xi_v (groups velocities, correlations)");
    add_note_reason(f, points, "xi_v_fit");
    figs.push_back(std::move(f));
  }
  {
    FigureData f;
    f.name = "dissipation_xi";
    f.title = "Viscous and frictional dissipation against the correlation length";
    f.x_label = kXiVLabel;
    f.y_label = "Γ_i / (N γ̇^2) (k_n d^2 t_0)";
    f.x_column = "xi_v";
    f.y_column = "gamma_over_n_rate2";
    f.log_x = f.log_y = true;
    add_per_group(f, points, groups, obs(kXiV), per_particle_rate2(kGammaVisc), 0, ": Γ_{visc}", false);
    add_per_group(f, points, groups, obs(kXiV), per_particle_rate2(kGammaFric), 1, ": Γ_{fric}", false);
    if (auto c = power_guide(f, 0, 2.0, "guide ∝ ξ_v^2 (Γ_{visc}, circles)", 2)) f.curves.push_back(*c);
    if (auto c = power_guide(f, 1, 3.0, "guide ∝ ξ_v^3 (Γ_{fric}, squares)", 4)) f.curves.push_back(*c);
    set_skip_reason(f, "xi_v with gamma_visc or gamma_fric (groups correlations, dissipation)");
    add_note_reason(f, points, "xi_v_fit");
    figs.push_back(std::move(f));
  }
  {
    FigureData f;
    f.name = "z_sigma";
    f.title = "Contact number against shear stress";
    f.x_label = kSigmaLabel;
    f.y_label = "z (contacts per particle)";
    f.x_column = "sigma";
    f.y_column = "z";
    f.log_x = true;
    figs.push_back(per_group(f, points, groups, obs(kSigma), obs(kZ), "both sigma and z (groups flow, contacts)"));
  }
  for (auto& f : p_q_figures(points, groups)) figs.push_back(std::move(f));
  {
    FigureData f;
    f.name = "dv_domega";
    f.title = "Translational against rotational velocity fluctuations";
    f.x_label = kRateLabel;
    f.y_label = "δv / δω (d)";
    f.x_column = "rate";
    f.y_column = "dv_over_domega";
    f.log_x = true;
    add_per_group(f, points, groups, rate_of(), dv_over_domega_of);
    f.curves.push_back({Curve::Kind::constant, kPaperDvOverDomega, 0.0, 0.0, 0.0, "paper: δv/δω = 0.32 d", -1, 2});
    set_skip_reason(f, "dv_over_domega (group velocities)");
    figs.push_back(std::move(f));
  }
  figs.push_back(correlation_figure(points, groups, kCAbsOmega, true));
  figs.push_back(correlation_figure(points, groups, kCOmega, false));
  {
    FigureData f;
    f.name = "loops_sigma";
    f.title = "Share of 3-loops in the contact network";
    f.x_label = kSigmaLabel;
    f.y_label = "n_3 / n_l (dimensionless)";
    f.x_column = "sigma";
    f.y_column = "n3_over_nl";
    f.log_x = true;
    figs.push_back(
        per_group(f, points, groups, obs(kSigma), n3_over_nl_of, "both sigma and n3_over_nl (group loops)"));
  }
  // A series can end empty (every bin of a function dropped): not drawn.
  for (auto& f : figs)
    f.series.erase(std::remove_if(f.series.begin(), f.series.end(), [](const Series& s) { return s.xy.empty(); }),
                   f.series.end());
  return figs;
}

}  // namespace rheo::report
