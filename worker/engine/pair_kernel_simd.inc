// The vector contact-pair kernel, written once over a vector-traits class V
// (pair_kernel_x86.cpp includes it inside each target region, so every
// instantiation is compiled for its instruction set). Each lane performs the
// operations of pair_kernel_scalar (pair_kernel_scalar.cpp) in the same
// order, including the sign-of-zero details (x - 0 * ny, the history of an
// untouched pair kept when it is already zero), so the lanes give the same
// bits as the scalar kernel. No includes: the including file provides them.

static_assert(kPairForceStride == 4, "V::store_pair_forces writes records of (F_x, F_y, F_t, 0)");

template <class V, bool Friction, bool Dashpot>
double pair_kernel_vec(const PairKernelArgs& a, int k0, int k1) {
  using D = typename V::D;
  using M = typename V::M;
  constexpr int W = V::W;
  const D L = V::set1(a.box.L), half = V::set1(a.box.half), mhalf = V::set1(-a.box.half);
  const D off = V::set1(a.box.offset), gdot = V::set1(a.gdot);
  const D kn = V::set1(a.p.kn), gn = V::set1(a.p.gamma_n), mu_kt = V::set1(Friction ? a.p.mu_over_kt() : 0.0);
  const D mkt = V::set1(-a.p.kt), hkt = V::set1(0.5 * a.p.kt), hdt = V::set1(a.hist_dt);
  const D one = V::set1(1.0), zero = V::zero();
  alignas(64) double e[W];
  double slide = 0.0;
  int k = k0;
  for (; k + W <= k1; k += W) {
    const std::int32_t* oi = a.owner + k;
    const std::int32_t* pj = a.partner + k;
    // The owners of W consecutive pairs ascend; when they lie within
    // V::kSpan consecutive particles, contiguous loads and a lane
    // permutation give the values a gather would (the same bits), at a
    // fraction of its cost.
    const std::int32_t o0 = oi[0];
    const bool near = oi[W - 1] - o0 < V::kSpan && o0 + V::kSpan <= a.n;
    const typename V::I own_idx = V::local_index(oi, o0);
    auto own = [&](const double* base) { return near ? V::span_permute(base + o0, own_idx) : V::gather(base, oi); };
    // The partners (the spatial sort keeps them in the owner's cell row and
    // the next) mostly lie in two windows of W particles: then two
    // contiguous loads and a permutation of them (AVX-512: one two-source
    // permutation; AVX2: one per window and a blend).
    const typename V::Windows win =
        V::windows_from(a.windows != nullptr ? a.windows[k / W] : partner_windows_of(pj, W, a.n));
    auto par = [&](const double* base) { return win.ok ? V::windows_permute(base, win) : V::gather(base, pj); };
    D dx = V::sub(own(a.x), par(a.x));
    D dy = V::sub(own(a.y), par(a.y));
    // minimum_image(): the y boundary first (with the offset), then x twice.
    const M up = V::gt(dy, half), dn = V::lt(dy, mhalf);
    dy = V::blend(up, dy, V::sub(dy, L));
    dx = V::blend(up, dx, V::sub(dx, off));
    dy = V::blend(dn, dy, V::add(dy, L));
    dx = V::blend(dn, dx, V::add(dx, off));
    const M p1 = V::gt(dx, half), n1 = V::lt(dx, mhalf);
    dx = V::blend(p1, dx, V::sub(dx, L));
    dx = V::blend(n1, dx, V::add(dx, L));
    const M p2 = V::mand(p1, V::gt(dx, half)), n2 = V::mand(n1, V::lt(dx, mhalf));
    dx = V::blend(p2, dx, V::sub(dx, L));
    dx = V::blend(n2, dx, V::add(dx, L));

    const D Ri = own(a.R), Rj = par(a.R);
    const D sum_r = V::add(Ri, Rj);
    const D r2 = V::add(V::mul(dx, dx), V::mul(dy, dy));
    const M touch = V::nge(r2, V::mul(sum_r, sum_r));  // !(r2 >= sum_r^2), as the scalar branch
    double* fk = a.f + kPairForceStride * k;
    if (V::bits(touch) == 0 && !Friction) {
      for (int l = 0; l < kPairForceStride * W; l += W) V::store(fk + l, zero);
      continue;
    }
    const D r = V::sqrt(r2);
    const D inv_r = V::div(one, r);
    const D nx = V::mul(dx, inv_r), ny = V::mul(dy, inv_r);
    D fn = V::mul(kn, V::sub(sum_r, r));
    D vx = zero, vy = zero;
    if constexpr (Friction || Dashpot) {
      vx = V::add(V::sub(own(a.ux), par(a.ux)), V::mul(gdot, dy));
      vy = V::sub(own(a.uy), par(a.uy));
    }
    if constexpr (Dashpot) fn = V::sub(fn, V::mul(gn, V::add(V::mul(vx, nx), V::mul(vy, ny))));
    D ft = zero;
    if constexpr (Friction) {
      const D wi = own(a.w), wj = par(a.w);
      // -vx ny + vy nx == vy nx - vx ny exactly (a + b = b + a, b + (-c) = b - c).
      const D vt = V::sub(V::sub(V::mul(vy, nx), V::mul(vx, ny)), V::add(V::mul(Ri, wi), V::mul(Rj, wj)));
      const D xi_old = V::load(a.xi + k);
      const D trial = V::add(xi_old, V::mul(vt, hdt));
      const D xi_max = V::mul(mu_kt, V::max(fn, zero));  // max(fn, 0) == (fn > 0 ? fn : 0), NaN included
      const M sl = V::gt(V::abs(trial), xi_max);
      const D xin = V::blend(sl, trial, V::copysign(xi_max, trial));
      ft = V::mul(mkt, xin);
      const M slide_m = V::mand(touch, sl);
      const M open_m = V::mandnot(touch, V::neq(xi_old, zero));
      V::store(a.xi + k, V::blend(touch, V::blend(open_m, xi_old, zero), xin));
      const unsigned sb = V::bits(slide_m);
      if (a.sliding != nullptr)
        for (int l = 0; l < W; ++l) a.sliding[k + l] = static_cast<std::uint8_t>((sb >> l) & 1u);
      const unsigned events = sb | V::bits(open_m);
      if (events != 0) {
        // Energies in pair order, as the scalar loop adds them.
        const D es = V::mul(V::mul(hkt, V::add(xi_old, xin)), V::sub(trial, xin));
        const D eo = V::mul(V::mul(hkt, xi_old), xi_old);
        V::store(e, V::blend(touch, eo, es));
        for (int l = 0; l < W; ++l)
          if ((events >> l) & 1u) slide += e[l];
      }
    }
    V::store_pair_forces(fk, V::zero_unless(touch, V::sub(V::mul(fn, nx), V::mul(ft, ny))),
                         V::zero_unless(touch, V::add(V::mul(fn, ny), V::mul(ft, nx))), V::zero_unless(touch, ft));
  }
  // The remainder one pair at a time, so each energy joins the running sum
  // in pair order (a sum over the remainder added at once would round apart).
  for (; k < k1; ++k) slide += pair_kernel_scalar<Friction, Dashpot>(a, k, k + 1);
  return slide;
}

template <class V>
PairKernel pair_kernel_vec_for(bool friction, bool dashpot) {
  if (friction) return dashpot ? pair_kernel_vec<V, true, true> : pair_kernel_vec<V, true, false>;
  return dashpot ? pair_kernel_vec<V, false, true> : pair_kernel_vec<V, false, false>;
}
