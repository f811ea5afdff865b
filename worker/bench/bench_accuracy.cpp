// Run time against error (docs/accuracy.md): for reference points
// (phi, rate), the error of the steady-state sigma, p, z and mu_m against the
// wall time spent, over three knobs, each against a long small-dt reference
// this program computes itself:
//   dt      timestep at a fixed strain budget (the systematic error)
//   target  error-targeted stopping at rel_error 8, 4, 2 % (strain budget)
//   n       particle count at a fixed strain budget (finite size)
// Every knob value runs several seeds. The systematic dt error is separated
// from the statistical one: bias = <mean over seeds> - reference, with its
// own standard error from the reported stderrs; and the dt biases of sigma
// are fitted by the leading Verlet error a dt^2 to find the largest dt whose
// bias stays below a tenth of a 2 % statistical error.
//
// Output (in --out-dir): accuracy_runs.tsv (one line per run),
// accuracy.dat (one line per knob value, the figure's data), accuracy.md
// (the markdown table), and the dt fit on stdout. docs/figures/accuracy.gp
// draws the figure from accuracy.dat.
//
//   bench_accuracy --points 0.80:1e-3 --n 1000 --seeds 2 --out-dir OUT
//
// More seeds for an earlier table: --earlier-runs OLD/accuracy_runs.tsv
// --first-seed (its seeds + 1) pools its ref and dt runs with the new ones
// (the fits and tables are over all of them; the new runs table holds both).

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/dt_rule.h"
#include "common/job_spec.h"
#include "common/result.h"
#include "worker/bench/bench_args.h"
#include "worker/run/job_runner.h"

namespace {

using rheo::bench::parse_list;

const std::vector<std::string> kObservables = {"sigma", "p", "z", "mu_m", "closure"};

struct Point {
  double phi, rate;
};

struct RunRecord {
  std::string knob;
  double value = 0;
  int seed = 0;
  int n = 0;
  double dt = 0;
  rheo::Result r;
};

std::vector<Point> parse_points(const std::string& s) {
  std::vector<Point> pts;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) throw std::invalid_argument("--points: expected phi:rate, got '" + item + "'");
    pts.push_back({std::stod(item.substr(0, colon)), std::stod(item.substr(colon + 1))});
  }
  return pts;
}

// The first columns of accuracy_runs.tsv (then mean, error and n_eff of
// each observable), as written and as read back by --earlier-runs.
const char* const kRunsColumns = "phi\trate\tknob\tvalue\tseed\tn\tdt\tstatus\tstrain\tsteady_strain\tsteps\twall_s";

// The runs of an earlier accuracy_runs.tsv (the table this program writes),
// to pool with new seeds of the same points and knob values: the earlier
// seeds are not rerun (pass --first-seed past them).
std::vector<std::pair<Point, RunRecord>> read_runs(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--earlier-runs: cannot read '" + path + "'");
  std::string line;
  std::getline(in, line);
  if (line.rfind(kRunsColumns, 0) != 0)
    throw std::invalid_argument("--earlier-runs: " + path + " does not start with this program's runs header");
  std::vector<std::pair<Point, RunRecord>> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, '\t');) f.push_back(c);
    const std::size_t want = 12 + 3 * kObservables.size();
    if (f.size() != want)
      throw std::invalid_argument("--earlier-runs: " + path + ": a line with " + std::to_string(f.size()) +
                                  " fields, expected " + std::to_string(want));
    Point pt{std::stod(f[0]), std::stod(f[1])};
    RunRecord rr;
    rr.knob = f[2];
    rr.value = std::stod(f[3]);
    rr.seed = std::stoi(f[4]);
    rr.n = std::stoi(f[5]);
    rr.dt = std::stod(f[6]);
    rr.r.status = rheo::status_from_string(f[7]);
    rr.r.strain = std::stod(f[8]);
    rr.r.steady_state_strain = std::stod(f[9]);
    rr.r.steps = std::stoll(f[10]);
    rr.r.wall_s = std::stod(f[11]);
    rr.r.reason = "(an earlier run)";
    for (std::size_t o = 0; o < kObservables.size(); ++o) {
      const double mean = std::stod(f[12 + 3 * o]);
      if (std::isnan(mean)) continue;
      rr.r.observables[kObservables[o]] = {mean, std::stod(f[13 + 3 * o]), std::stod(f[14 + 3 * o])};
    }
    out.emplace_back(pt, std::move(rr));
  }
  return out;
}

struct Aggregate {
  double wall = 0, psteps = 0, strain = 0;
  std::map<std::string, double> mean, se, rms_dev;  // rms_dev: rms over seeds of (mean_s - ref)
  int runs = 0;
};

Aggregate aggregate(const std::vector<RunRecord>& runs, const std::map<std::string, double>& ref_mean) {
  Aggregate a;
  for (const auto& rr : runs) {
    a.wall += rr.r.wall_s;
    a.psteps += static_cast<double>(rr.r.steps) * rr.n;
    a.strain += rr.r.strain;
  }
  const double k = static_cast<double>(runs.size());
  a.runs = static_cast<int>(runs.size());
  a.wall /= k;
  a.psteps /= k;
  a.strain /= k;
  for (const auto& name : kObservables) {
    double m = 0, v = 0, dev2 = 0;
    int have = 0;
    for (const auto& rr : runs) {
      auto it = rr.r.observables.find(name);
      if (it == rr.r.observables.end()) continue;
      m += it->second.mean;
      v += it->second.stderr_ * it->second.stderr_;
      auto ri = ref_mean.find(name);
      if (ri != ref_mean.end()) dev2 += (it->second.mean - ri->second) * (it->second.mean - ri->second);
      ++have;
    }
    if (!have) continue;
    a.mean[name] = m / have;
    a.se[name] = std::sqrt(v) / have;  // stderr of the mean over seeds, from the reported stderrs
    a.rms_dev[name] = std::sqrt(dev2 / have);
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Error of steady-state observables against wall time, over dt, strain budget and N"};
  std::string points_text = "0.78:1e-3,0.80:1e-3";
  int n0 = 1000;
  std::string dts_text = "0.02,0.05,0.1,0.2,0.4";
  double ref_dt = 0.01;
  double ref_strain = 8.0;
  double knob_strain = 4.0;
  std::string targets_text = "0.08,0.04,0.02";
  double target_strain_max = 12.0;
  std::string ns_text = "250,2500";
  int seeds = 2;
  int first_seed = 1;
  double transient = 1.0;
  std::string out_dir = ".";
  app.add_option("--points", points_text, "phi:rate list");
  app.add_option("--n", n0, "particle count of the reference and of the dt and target knobs");
  app.add_option("--dts", dts_text, "timesteps of the dt knob");
  app.add_option("--ref-dt", ref_dt, "timestep of the reference");
  app.add_option("--ref-strain", ref_strain, "strain budget of each reference run");
  app.add_option("--strain", knob_strain, "strain budget of the dt and n knobs");
  app.add_option("--targets", targets_text, "rel_error targets of the target knob");
  app.add_option("--target-strain-max", target_strain_max, "strain cap of the target knob");
  app.add_option("--ns", ns_text, "particle counts of the n knob (empty: skip)");
  app.add_option("--seeds", seeds, "independent seeds per knob value");
  app.add_option("--first-seed", first_seed, "the first of the seeds (more seeds for an earlier table: its count + 1)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--transient", transient, "run.strain_transient_min of every run");
  std::string earlier_path;
  app.add_option("--earlier-runs", earlier_path,
                 "an earlier accuracy_runs.tsv: its ref and dt runs of the same points, values and --n are pooled "
                 "with the new seeds, and copied into the new runs table");
  app.add_option("--out-dir", out_dir, "where the tables go");
  CLI11_PARSE(app, argc, argv);

  const std::vector<Point> points = parse_points(points_text);
  const std::vector<double> dts = parse_list(dts_text), targets = parse_list(targets_text), ns = parse_list(ns_text);
  const double tc = rheo::dt_rule::contact_time(rheo::ModelParams{});
  std::cout << "binary contact time t_c = " << tc << "\n";

  std::vector<std::pair<Point, RunRecord>> earlier;
  try {
    if (!earlier_path.empty()) earlier = read_runs(earlier_path);
  } catch (const std::exception& e) {
    std::cerr << "bench_accuracy: " << e.what() << "\n";
    return 2;
  }
  for (const auto& [p, rr] : earlier)
    if (rr.seed >= first_seed && rr.seed < first_seed + seeds) {
      std::cerr << "bench_accuracy: --earlier-runs holds seed " << rr.seed << ", one of the new seeds " << first_seed
                << " - " << first_seed + seeds - 1 << "; --first-seed must be past the earlier seeds\n";
      return 2;
    }
  std::ofstream runs_out(out_dir + "/accuracy_runs.tsv");
  runs_out << kRunsColumns;
  for (const auto& o : kObservables) runs_out << "\t" << o << "\t" << o << "_err\t" << o << "_neff";
  runs_out << "\n";
  std::ofstream dat(out_dir + "/accuracy.dat");
  dat << "# phi rate knob value wall_s particle_steps strain sigma_rel_rms sigma_rel_bias sigma_rel_bias_err"
         " p_rel_rms z_rel_rms mu_m_rel_rms\n";
  std::ofstream md(out_dir + "/accuracy.md");
  md << "| phi | rate | knob | value | runs | wall s | strain | sigma | bias sigma | rms err sigma | p | bias p | z | bias z | mu_m | bias mu_m | closure |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

  auto write_row = [&](const Point& pt, const RunRecord& rr) {
    runs_out << pt.phi << "\t" << pt.rate << "\t" << rr.knob << "\t" << rr.value << "\t" << rr.seed << "\t" << rr.n
             << "\t" << rr.dt << "\t" << rheo::to_string(rr.r.status) << "\t" << rr.r.strain << "\t"
             << rr.r.steady_state_strain << "\t" << rr.r.steps << "\t" << rr.r.wall_s;
    for (const auto& o : kObservables) {
      auto it = rr.r.observables.find(o);
      if (it == rr.r.observables.end())
        runs_out << "\tnan\tnan\tnan";
      else
        runs_out << "\t" << std::setprecision(10) << it->second.mean << "\t" << it->second.stderr_ << "\t"
                 << it->second.n_eff << std::setprecision(6);
    }
    runs_out << "\n" << std::flush;
  };

  auto run_one = [&](const Point& pt, const std::string& knob, double value, int seed, int n, double dt,
                     double strain_max, double rel_error) {
    rheo::JobSpec job;
    job.phi = pt.phi;
    job.rate = pt.rate;
    job.n = n;
    job.seed = static_cast<std::uint64_t>(seed);
    job.numerics.dt = dt;
    job.run.strain_max = strain_max;
    job.run.strain_transient_min = transient;
    job.run.rel_error = rel_error;
    job.observables = {"flow", "contacts", "dissipation"};
    RunRecord rr{knob, value, seed, n, dt, rheo::run_job(job)};
    write_row(pt, rr);
    std::cerr << "phi " << pt.phi << " rate " << pt.rate << " " << knob << "=" << value << " seed " << seed << ": "
              << rheo::to_string(rr.r.status) << " strain " << rr.r.strain << " wall " << rr.r.wall_s << " s";
    if (rr.r.observables.count("sigma"))
      std::cerr << " sigma " << rr.r.observables.at("sigma").mean << " +- " << rr.r.observables.at("sigma").stderr_;
    std::cerr << "\n";
    return rr;
  };
  // The earlier runs of a point, knob and value at the same N and strain
  // budget, in the order they were read (a run that ended on its budget ran
  // to it; others are kept as they ended).
  auto earlier_of = [&](const Point& pt, const std::string& knob, double value, double strain_max) {
    std::vector<RunRecord> out;
    for (const auto& [p, rr] : earlier)
      if (std::fabs(p.phi - pt.phi) < 1e-9 && std::fabs(p.rate / pt.rate - 1) < 1e-6 && rr.knob == knob &&
          std::fabs(rr.value / value - 1) < 1e-6 && rr.n == n0 &&
          (rr.r.status != rheo::Status::budget_exhausted || std::fabs(rr.r.strain / strain_max - 1) < 1e-6)) {
        write_row(p, rr);
        out.push_back(rr);
      }
    return out;
  };

  for (const Point& pt : points) {
    // The reference: dt_ref, long runs, several seeds, pooled.
    std::vector<RunRecord> ref_runs = earlier_of(pt, "ref", ref_dt, ref_strain);
    for (int s = first_seed; s < first_seed + seeds; ++s) ref_runs.push_back(run_one(pt, "ref", ref_dt, s, n0, ref_dt, ref_strain, 1e-9));
    const Aggregate ref = aggregate(ref_runs, {});
    std::map<std::string, double> ref_mean = ref.mean;

    auto report = [&](const std::string& knob, double value, const std::vector<RunRecord>& runs) {
      const Aggregate a = aggregate(runs, ref_mean);
      auto rel = [&](const std::map<std::string, double>& m, const std::string& o) {
        auto it = m.find(o);
        auto ri = ref_mean.find(o);
        return (it == m.end() || ri == ref_mean.end()) ? NAN : it->second / ri->second;
      };
      auto bias = [&](const std::string& o) { return a.mean.count(o) ? a.mean.at(o) - ref_mean.at(o) : NAN; };
      auto bias_err = [&](const std::string& o) {
        return a.se.count(o) ? std::hypot(a.se.at(o), ref.se.at(o)) : NAN;
      };
      dat << pt.phi << " " << pt.rate << " " << knob << " " << value << " " << a.wall << " " << a.psteps << " "
          << a.strain << " " << rel(a.rms_dev, "sigma") << " " << bias("sigma") / ref_mean["sigma"] << " "
          << bias_err("sigma") / ref_mean["sigma"] << " " << rel(a.rms_dev, "p") << " " << rel(a.rms_dev, "z") << " "
          << rel(a.rms_dev, "mu_m") << "\n"
          << std::flush;
      auto pm = [&](const std::string& o) {
        std::ostringstream os;
        if (!a.mean.count(o)) return std::string("-");
        os << std::setprecision(4) << a.mean.at(o) << " ± " << std::setprecision(2) << a.se.at(o);
        return os.str();
      };
      auto pb = [&](const std::string& o) {
        std::ostringstream os;
        if (!a.mean.count(o) || knob == "ref") return std::string("-");
        os << std::showpos << std::setprecision(2) << 100 * bias(o) / ref_mean.at(o) << std::noshowpos << " ± "
           << 100 * bias_err(o) / std::fabs(ref_mean.at(o)) << " %";
        return os.str();
      };
      std::ostringstream rms;
      rms << std::setprecision(2) << 100 * rel(a.rms_dev, "sigma") << " %";
      md << "| " << pt.phi << " | " << pt.rate << " | " << knob << " | " << value << " | " << a.runs << " | "
         << std::setprecision(3) << a.wall << " | " << a.strain << " | " << pm("sigma") << " | " << pb("sigma")
         << " | " << (knob == "ref" ? "-" : rms.str()) << " | " << pm("p") << " | " << pb("p") << " | " << pm("z")
         << " | " << pb("z") << " | " << pm("mu_m") << " | " << pb("mu_m") << " | " << pm("closure") << " |\n"
         << std::flush;
      return a;
    };
    report("ref", ref_dt, ref_runs);

    // dt knob, and the fit of the sigma bias to a dt^2 (weighted least
    // squares through the origin: the Verlet error is even in dt, its
    // leading term dt^2).
    double sxx = 0, sxy = 0, lxx = 0, lxy = 0;  // dt^2 fit; linear fit (if the error were first order)
    for (double dt : dts) {
      std::vector<RunRecord> runs = earlier_of(pt, "dt", dt, knob_strain);
      for (int s = first_seed; s < first_seed + seeds; ++s) runs.push_back(run_one(pt, "dt", dt, s, n0, dt, knob_strain, 1e-9));
      bool all_ok = true;
      for (const auto& rr : runs)
        all_ok = all_ok && rheo::finished_run(rr.r.status);
      if (!all_ok) {
        std::cout << "phi " << pt.phi << " rate " << pt.rate << ": dt " << dt << " unstable (" << runs[0].r.reason
                  << ")\n";
        md << "| " << pt.phi << " | " << pt.rate << " | dt | " << dt << " | " << runs.size()
           << " | - | - | unstable | | | | | | | | | |\n";
        continue;
      }
      const Aggregate a = report("dt", dt, runs);
      const double b = (a.mean.at("sigma") - ref_mean.at("sigma")) / ref_mean.at("sigma");
      const double e = std::hypot(a.se.at("sigma"), ref.se.at("sigma")) / ref_mean.at("sigma");
      const double x = dt * dt - ref_dt * ref_dt;  // the reference carries its own small dt^2 bias
      sxx += x * x / (e * e);
      sxy += x * b / (e * e);
      const double x1 = dt - ref_dt;
      lxx += x1 * x1 / (e * e);
      lxy += x1 * b / (e * e);
    }
    if (sxx > 0) {
      const double a_fit = sxy / sxx, a_err = 1.0 / std::sqrt(sxx);
      // Largest dt whose |bias| = |a| dt^2 is below 0.1 x 2 %, taking the
      // fit's upper 2-sigma bound on |a| (a bias we cannot exclude).
      const double a_hi = std::fabs(a_fit) + 2 * a_err;
      const double dt_star = std::sqrt(0.002 / a_hi);
      std::cout << "phi " << pt.phi << " rate " << pt.rate << ": sigma bias / sigma = (" << a_fit << " +- " << a_err
                << ") dt^2; |bias| < 0.2 % (2-sigma bound) for dt < " << dt_star << " = t_c / " << tc / dt_star
                << "\n";
      md << "\nphi " << pt.phi << " rate " << pt.rate << ": fit sigma bias / sigma = (" << a_fit << " ± " << a_err
         << ") dt^2, so |bias| < 0.2 % (2-sigma bound) for dt < " << dt_star << " = t_c / " << tc / dt_star << "\n\n"
;
      // The same bound if the bias were first order in dt (closure is, see
      // docs/accuracy.md): |c| dt < 0.2 %.
      const double c_fit = lxy / lxx, c_err = 1.0 / std::sqrt(lxx);
      const double dt_lin = 0.002 / (std::fabs(c_fit) + 2 * c_err);
      std::cout << "phi " << pt.phi << " rate " << pt.rate << ": linear fit sigma bias / sigma = (" << c_fit << " +- "
                << c_err << ") dt; |bias| < 0.2 % (2-sigma bound) for dt < " << dt_lin << " = t_c / " << tc / dt_lin
                << "\n";
      md << "phi " << pt.phi << " rate " << pt.rate << " (linear model): sigma bias / sigma = (" << c_fit << " ± " << c_err
         << ") dt, |bias| < 0.2 % (2-sigma bound) for dt < " << dt_lin << " = t_c / " << tc / dt_lin << "\n\n"
         << "| phi | rate | knob | value | runs | wall s | strain | sigma | bias sigma | rms err sigma | p | bias p | z | bias z | mu_m | bias mu_m | closure |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    }

    // Error-targeted stopping (strain budget knob), at the default dt.
    const double dt0 = rheo::Numerics{}.dt;
    for (double t : targets) {
      std::vector<RunRecord> runs;
      for (int s = first_seed; s < first_seed + seeds; ++s) runs.push_back(run_one(pt, "target", t, s, n0, dt0, target_strain_max, t));
      report("target", t, runs);
    }
    // Finite size.
    for (double nn : ns) {
      std::vector<RunRecord> runs;
      for (int s = first_seed; s < first_seed + seeds; ++s)
        runs.push_back(run_one(pt, "n", nn, s, static_cast<int>(nn), dt0, knob_strain, 1e-9));
      report("n", nn, runs);
    }
  }
  return 0;
}
