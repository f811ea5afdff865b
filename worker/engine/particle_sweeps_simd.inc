// The vector particle sweeps (particle_sweeps.h), written once over a
// vector-traits class V (simd_traits_avx2.inc, simd_traits_avx512.inc);
// particle_sweeps_x86.cpp includes this inside each target region. Per lane
// the operations of kick_drift_scalar and close_kick_scalar in the same order
// (no FMA: -ffp-contract=off); the wrap of lees_edwards.h as conditional
// shifts and selects on the same comparisons (a value computed where a
// branch would skip it and then not selected changes no bit), and the max
// as (m < d2 ? d2 : m), as std::max;
// the remainders through the scalar sweeps. No includes: the including file
// provides them.

// Steps 1-2 after the half kick, for the W particles from i with their
// kicked velocities ux, uy: drift, displacement, wrap; returns the running
// max |D|^2 with theirs.
template <class V>
struct Drift {
  using D = typename V::D;
  using M = typename V::M;
  D dt, gdot, half, L, off, zero;
  explicit Drift(const KickDriftArgs& a)
      : dt(V::set1(a.dt)), gdot(V::set1(a.gdot)), half(V::set1(0.5)), L(V::set1(a.box.L)),
        off(V::set1(a.box.offset)), zero(V::zero()) {}
  D operator()(const KickDriftArgs& a, int i, D ux, D uy, D mx) const {
    const D ddx = V::mul(ux, dt), ddy = V::mul(uy, dt);
    D y = V::load(a.y + i);
    D x = V::add(V::load(a.x + i), V::add(ddx, V::mul(V::mul(gdot, V::add(y, V::mul(half, ddy))), dt)));
    y = V::add(y, ddy);
    const D Dx = V::add(V::load(a.Dx + i), ddx);
    const D Dy = V::add(V::load(a.Dy + i), ddy);
    V::store(a.Dx + i, Dx);
    V::store(a.Dy + i, Dy);
    const D d2 = V::add(V::mul(Dx, Dx), V::mul(Dy, Dy));
    mx = V::blend(V::lt(mx, d2), mx, d2);
    // wrap_into_box: y first (with the offset), then x.
    const M top = V::ge(y, L);
    const M bot = V::mandnot(top, V::lt(y, zero));
    y = V::sub_where(top, y, L);
    x = V::sub_where(top, x, off);
    y = V::add_where(bot, y, L);
    x = V::add_where(bot, x, off);
    y = V::blend(V::mand(bot, V::ge(y, L)), y, zero);  // y was -tiny and rounded to L
    const M right = V::ge(x, L);
    const M left = V::mandnot(right, V::lt(x, zero));
    x = V::sub_where(right, x, L);
    x = V::sub_where(V::mand(right, V::ge(x, L)), x, L);
    x = V::add_where(left, x, L);
    x = V::add_where(V::mand(left, V::lt(x, zero)), x, L);
    x = V::blend(V::mand(left, V::ge(x, L)), x, zero);
    V::store(a.x + i, x);
    V::store(a.y + i, y);
    return mx;
  }
};

// The largest lane of mx and of the scalar remainder's max.
template <class V>
double max_of(typename V::D mx, double rest) {
  alignas(64) double lanes[V::W];
  V::store(lanes, mx);
  double max_d2 = 0.0;
  for (double v : lanes) max_d2 = max_d2 < v ? v : max_d2;
  return max_d2 < rest ? rest : max_d2;
}

template <class V, bool Spin>
double kick_drift_vec(const KickDriftArgs& a, int i0, int i1) {
  using D = typename V::D;
  constexpr int W = V::W;
  const D h = V::set1(a.h);
  const Drift<V> drift(a);
  D mx = V::zero();
  int i = i0;
  for (; i + W <= i1; i += W) {
    const D im = V::load(a.im + i);
    const D ux = V::add(V::load(a.ux + i), V::mul(V::mul(h, V::load(a.fx + i)), im));
    const D uy = V::add(V::load(a.uy + i), V::mul(V::mul(h, V::load(a.fy + i)), im));
    V::store(a.ux + i, ux);
    V::store(a.uy + i, uy);
    if constexpr (Spin)
      V::store(a.w + i, V::add(V::load(a.w + i), V::mul(V::mul(h, V::load(a.tq + i)), V::load(a.iI + i))));
    mx = drift(a, i, ux, uy, mx);
  }
  return max_of<V>(mx, kick_drift_scalar<Spin>(a, i, i1));
}

template <class V, bool Spin>
void close_kick_vec(const CloseKickArgs& a, int i0, int i1) {
  using D = typename V::D;
  constexpr int W = V::W;
  const D mzeta = V::set1(-a.zeta), gdot = V::set1(a.gdot), h = V::set1(a.h);
  int i = i0;
  for (; i + W <= i1; i += W) {
    const D ux = V::load(a.ux + i), uy = V::load(a.uy + i), im = V::load(a.im + i);
    // fx += -zeta ux - m gdot uy; fy += -zeta uy (the scalar sweep's order).
    const D fx = V::add(V::load(a.fx + i), V::sub(V::mul(mzeta, ux), V::mul(V::mul(V::load(a.m + i), gdot), uy)));
    const D fy = V::add(V::load(a.fy + i), V::mul(mzeta, uy));
    V::store(a.fx + i, fx);
    V::store(a.fy + i, fy);
    V::store(a.ux + i, V::add(ux, V::mul(V::mul(h, fx), im)));
    V::store(a.uy + i, V::add(uy, V::mul(V::mul(h, fy), im)));
    if constexpr (Spin)
      V::store(a.w + i, V::add(V::load(a.w + i), V::mul(V::mul(h, V::load(a.tq + i)), V::load(a.iI + i))));
  }
  close_kick_scalar<Spin>(a, i, i1);
}

// The closing sweep of one step and the first sweep of the next in one pass
// over the particles: per lane the operations of close_kick_vec, then those
// of kick_drift_vec (whose half kick uses the force the closing one left,
// drag included), each half kick's (h F) / m computed as its own sweep
// computes it. c and a point at the same particle arrays
// (particle_sweeps.h); c's are read for the force, mass and drag, a's for
// the rest. Returns the max |D|^2 as kick_drift_vec does.
template <class V, bool Spin>
double close_kick_drift_vec(const CloseKickArgs& c, const KickDriftArgs& a, int i0, int i1) {
  using D = typename V::D;
  constexpr int W = V::W;
  const D mzeta = V::set1(-c.zeta), cgdot = V::set1(c.gdot), ch = V::set1(c.h), h = V::set1(a.h);
  const Drift<V> drift(a);
  D mx = V::zero();
  int i = i0;
  for (; i + W <= i1; i += W) {
    const D im = V::load(a.im + i);
    D ux = V::load(a.ux + i), uy = V::load(a.uy + i);
    const D fx = V::add(V::load(c.fx + i), V::sub(V::mul(mzeta, ux), V::mul(V::mul(V::load(c.m + i), cgdot), uy)));
    const D fy = V::add(V::load(c.fy + i), V::mul(mzeta, uy));
    V::store(c.fx + i, fx);
    V::store(c.fy + i, fy);
    ux = V::add(V::add(ux, V::mul(V::mul(ch, fx), im)), V::mul(V::mul(h, fx), im));
    uy = V::add(V::add(uy, V::mul(V::mul(ch, fy), im)), V::mul(V::mul(h, fy), im));
    V::store(a.ux + i, ux);
    V::store(a.uy + i, uy);
    if constexpr (Spin) {
      const D tq = V::load(a.tq + i), iI = V::load(a.iI + i);
      const D w = V::add(V::load(a.w + i), V::mul(V::mul(ch, tq), iI));
      V::store(a.w + i, V::add(w, V::mul(V::mul(h, tq), iI)));
    }
    mx = drift(a, i, ux, uy, mx);
  }
  close_kick_scalar<Spin>(c, i, i1);
  return max_of<V>(mx, kick_drift_scalar<Spin>(a, i, i1));
}
