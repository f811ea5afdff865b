#include "worker/run/microstructure.h"

#include <cmath>
#include <stdexcept>

#include "worker/analysis/binned_function.h"
#include "worker/analysis/configuration_check.h"
#include "worker/analysis/connectivity.h"
#include "worker/analysis/contact_network.h"
#include "worker/analysis/correlations.h"
#include "worker/analysis/loops.h"
#include "worker/io/snapshot_picture.h"
#include "worker/io/xyz.h"

#include <fstream>

namespace rheo {

namespace {

// Trapezoid integral of a normalised correlation through (0, 1), up to its
// first non-positive value (as analysis::fit_exponential_decay does).
double integral_length(const analysis::BinnedFunction& f) {
  double xp = 0.0, cp = 1.0, sum = 0.0;
  for (int k = 0; k < f.bins(); ++k) {
    if (f.count[k] <= 0) continue;
    if (f.value[k] <= 0) break;
    sum += 0.5 * (cp + f.value[k]) * (f.x[k] - xp);
    xp = f.x[k], cp = f.value[k];
  }
  return sum;
}

Estimate estimate(const std::vector<double>& v) {
  Estimate e;
  const double n = static_cast<double>(v.size());
  if (v.empty()) return e;
  for (double x : v) e.mean += x / n;
  if (v.size() >= 2) {
    double var = 0;
    for (double x : v) var += (x - e.mean) * (x - e.mean) / (n - 1);
    e.stderr_ = std::sqrt(var / n);
  }
  e.n_eff = n;
  return e;
}

void put_doubles(BlobWriter& w, const std::vector<double>& v) { w.put_vector(v); }

}  // namespace

MicrostructureAccumulator::MicrostructureAccumulator(const JobSpec& job)
    : correlations_(job.wants("correlations")),
      connectivity_(job.wants("connectivity")),
      loops_(job.wants("loops")),
      snapshot_(job.wants("snapshot")) {}

bool MicrostructureAccumulator::active() const {
  return correlations_ || connectivity_ || loops_ || snapshot_;
}

void MicrostructureAccumulator::add_function(const std::string& name, const std::vector<double>& x,
                                             const std::vector<double>& value, const std::vector<double>& err,
                                             const std::vector<double>& count) {
  FunctionSums& f = functions_[name];
  if (f.x.empty()) {
    f.x = x;
    f.sum.assign(x.size(), 0.0);
    f.sum2.assign(x.size(), 0.0);
    f.samples.assign(x.size(), 0.0);
    f.count.assign(x.size(), 0.0);
    f.err_first = err;
    f.bin_width = x.size() >= 2 ? x[1] - x[0] : 2.0 * (x.empty() ? 0.0 : x[0]);
  }
  // The bins follow from L, fixed for a job: a different layout is a bug.
  if (f.x.size() != x.size())
    throw std::runtime_error("microstructure: " + name + " changed its bins between samples");
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (count[k] <= 0) continue;
    f.sum[k] += value[k];
    f.sum2[k] += value[k] * value[k];
    f.samples[k] += 1.0;
    f.count[k] += count[k];
  }
}

void MicrostructureAccumulator::sample(const Configuration& c) {
  analysis::check_configuration(c);
  ++samples_;
  if (snapshot_) {
    last_ = c;
    has_last_ = true;
  }
  if (!correlations_ && !connectivity_ && !loops_) return;
  const analysis::ContactNetwork net = analysis::contact_network(c);
  if (correlations_) {
    const int n = c.size();
    if (static_cast<int>(c.uy.size()) != n || static_cast<int>(c.omega.size()) != n) {
      notes_["correlations"] = "skipped: the configuration has no velocities or spins";
    } else {
      const analysis::Correlations k = analysis::compute_correlations(c);
      add_function("C_v", k.c_v.x, k.c_v.value, k.c_v.err, k.c_v.count);
      add_function("C_absomega", k.c_absomega.x, k.c_absomega.value, k.c_absomega.err, k.c_absomega.count);
      add_function("C_omega", k.c_omega.x, k.c_omega.value, k.c_omega.err, k.c_omega.count);
      add_scalar("xi_v_integral", integral_length(k.c_v));
      add_scalar("xi_omega_integral", integral_length(k.c_absomega));
    }
  }
  if (connectivity_) {
    const analysis::BinnedFunction p = analysis::connectivity_histogram(c, net);
    add_function("P_q", p.x, p.value, p.err, p.count);
  }
  if (loops_) {
    auto record = [&](const std::string& prefix, const analysis::LoopStats& s) {
      add_scalar(prefix + "n_loops", s.n_loops());
      for (int k = 3; k <= 8; ++k) add_scalar(prefix + "n" + std::to_string(k), s.n_k(k));
      add_scalar(prefix + "n9plus", s.n_k(9));
      add_scalar(prefix + "n3_over_nl", s.n3_over_nl());
    };
    const analysis::LoopStats all = analysis::count_loops(net);
    record("", all);
    add_scalar("euler_defect", all.euler_defect());
    record("stick_", analysis::count_loops(analysis::sticking_subnetwork(net)));
    if (c.contacts.empty())
      notes_["stick_loops"] = "contacts found from overlaps carry no sliding flags: stick_ equals all";
  }
}

void MicrostructureAccumulator::finish(Result& r) const {
  if (!active()) return;
  r.notes["microstructure_samples"] = std::to_string(samples_);
  for (const auto& [name, v] : series_) r.observables[name] = estimate(v);
  std::map<std::string, analysis::BinnedFunction> mean_functions;
  for (const auto& [name, f] : functions_) {
    Function1D out;
    analysis::BinnedFunction b;
    b.bin_width = f.bin_width;
    for (std::size_t k = 0; k < f.x.size(); ++k) {
      const double n = f.samples[k];
      if (n <= 0) continue;  // no pairs in any sample (e.g. r < 1 in C_omega)
      const double mean = f.sum[k] / n;
      double err = f.err_first[k];
      if (samples_ >= 2 && n >= 2) err = std::sqrt(std::max(0.0, f.sum2[k] / n - mean * mean) * n / (n - 1) / n);
      out.x.push_back(f.x[k]);
      out.value.push_back(mean);
      out.err.push_back(err);
      b.x.push_back(f.x[k]);
      b.value.push_back(mean);
      b.err.push_back(err);
      b.count.push_back(f.count[k]);
    }
    r.functions[name] = out;
    mean_functions[name] = b;
  }
  // Correlation lengths from the averaged functions (analysis/correlations.h).
  auto length = [&](const std::string& fn, const std::string& obs) {
    const auto it = mean_functions.find(fn);
    if (it == mean_functions.end()) return;
    const analysis::DecayFit fit = analysis::fit_exponential_decay(it->second);
    if (!fit.ok) {
      r.notes[obs + "_fit"] = "no fit: " + fit.why;
      return;
    }
    r.observables[obs] = {fit.xi, fit.xi_err, static_cast<double>(samples_)};
    r.notes[obs + "_box_bounded"] = fit.box_bounded ? "true" : "false";
    char buf[128];
    std::snprintf(buf, sizeof buf, "exp(-x/xi) on ln C over x in [%.2f, %.2f], %d bins", fit.fit_from,
                  fit.fit_to, fit.fit_bins);
    r.notes[obs + "_fit"] = buf;
  };
  length("C_v", "xi_v");
  length("C_absomega", "xi_omega");
  for (const auto& [k, v] : notes_) r.notes[k] = v;
}

const Configuration* MicrostructureAccumulator::last_configuration() const {
  return has_last_ ? &last_ : nullptr;
}

// Blob layout (in order): format tag, group flags, samples, series, functions,
// notes, last configuration.
namespace {
constexpr std::uint32_t kBlobTag = 0x4d494331;  // "MIC1"
}

void MicrostructureAccumulator::save(BlobWriter& w) const {
  w.put(kBlobTag);
  w.put<std::uint8_t>(correlations_), w.put<std::uint8_t>(connectivity_);
  w.put<std::uint8_t>(loops_), w.put<std::uint8_t>(snapshot_);
  w.put<std::int32_t>(samples_);
  w.put<std::uint64_t>(series_.size());
  for (const auto& [name, v] : series_) {
    w.put_string(name);
    put_doubles(w, v);
  }
  w.put<std::uint64_t>(functions_.size());
  for (const auto& [name, f] : functions_) {
    w.put_string(name);
    for (const auto* v : {&f.x, &f.sum, &f.sum2, &f.err_first, &f.samples, &f.count}) put_doubles(w, *v);
    w.put(f.bin_width);
  }
  w.put<std::uint64_t>(notes_.size());
  for (const auto& [k, v] : notes_) {
    w.put_string(k);
    w.put_string(v);
  }
  w.put<std::uint8_t>(has_last_);
  if (has_last_) {
    w.put(last_.L), w.put(last_.strain), w.put(last_.rate);
    for (const auto* v : {&last_.x, &last_.y, &last_.radius, &last_.ux, &last_.uy, &last_.omega}) put_doubles(w, *v);
    w.put_vector(last_.contacts);
  }
}

void MicrostructureAccumulator::load(BlobReader& r) {
  if (r.get<std::uint32_t>() != kBlobTag) throw std::runtime_error("microstructure checkpoint: unknown format");
  const bool c = r.get<std::uint8_t>(), k = r.get<std::uint8_t>(), l = r.get<std::uint8_t>(), s = r.get<std::uint8_t>();
  if (c != correlations_ || k != connectivity_ || l != loops_ || s != snapshot_)
    throw std::runtime_error("microstructure checkpoint: written for other observable groups");
  MicrostructureAccumulator a = *this;
  a.samples_ = r.get<std::int32_t>();
  a.series_.clear();
  for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
    std::string name = r.get_string();
    a.series_[name] = r.get_vector<double>();
  }
  a.functions_.clear();
  for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
    FunctionSums& f = a.functions_[r.get_string()];
    for (auto* v : {&f.x, &f.sum, &f.sum2, &f.err_first, &f.samples, &f.count}) *v = r.get_vector<double>();
    f.bin_width = r.get<double>();
  }
  a.notes_.clear();
  for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
    std::string key = r.get_string();
    a.notes_[key] = r.get_string();
  }
  a.has_last_ = r.get<std::uint8_t>();
  a.last_ = Configuration{};
  if (a.has_last_) {
    a.last_.L = r.get<double>(), a.last_.strain = r.get<double>(), a.last_.rate = r.get<double>();
    for (auto* v : {&a.last_.x, &a.last_.y, &a.last_.radius, &a.last_.ux, &a.last_.uy, &a.last_.omega})
      *v = r.get_vector<double>();
    a.last_.contacts = r.get_vector<Contact>();
  }
  *this = std::move(a);  // all or nothing
}

void write_snapshot(const Configuration& c, const std::string& prefix) {
  io::write_xyz_file(prefix + ".xyz", c);
  {
    const std::string path = prefix + ".contacts.dat";
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    io::write_contacts(out, c);
  }
  io::write_png(prefix + ".png", c);
  io::write_svg(prefix + ".svg", c);
}

}  // namespace rheo
