#include "common/scalar_series.h"

#include <stdexcept>

namespace rheo {

namespace {

// The series in a fixed order, for save/load/truncate.
template <class S, class F>
void for_each_double(S& s, F f) {
  for (auto* v : {&s.strain, &s.pxx, &s.pxy, &s.pyx, &s.pyy, &s.n_contacts, &s.n_sliding, &s.n_rattlers, &s.z_nr,
                  &s.gamma_visc, &s.gamma_dashpot, &s.gamma_slide, &s.u2, &s.var_omega})
    f(*v);
}

}  // namespace

std::vector<double> ScalarSeries::sigma() const {
  std::vector<double> s(pyx.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = -pyx[i];
  return s;
}

std::vector<double> ScalarSeries::pressure() const {
  std::vector<double> p(pxx.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 0.5 * (pxx[i] + pyy[i]);
  return p;
}

void ScalarSeries::truncate(std::size_t n) {
  if (n >= size()) return;
  step.resize(n);
  for_each_double(*this, [n](std::vector<double>& v) { v.resize(n); });
}

void ScalarSeries::save(BlobWriter& w) const {
  w.put_vector(step);
  for_each_double(*this, [&w](const std::vector<double>& v) { w.put_vector(v); });
}

void ScalarSeries::load(BlobReader& r) {
  step = r.get_vector<std::int64_t>();
  for_each_double(*this, [&r, this](std::vector<double>& v) {
    v = r.get_vector<double>();
    if (v.size() != step.size()) throw std::runtime_error("checkpoint: scalar series of unequal length");
  });
}

}  // namespace rheo
