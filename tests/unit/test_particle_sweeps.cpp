// The step's two particle sweeps (worker/engine/particle_sweeps.h) on every
// path against the scalar sweeps, bit for bit, on particles placed at the
// Lees-Edwards wrap's edge cases (wrap_into_box, lees_edwards.h): y just
// below 0 that rounds to L when L is added (kept at 0), y above L (x shifted
// by the offset), x beyond L and beyond 2 L (two wraps), x just below 0
// that rounds to L, x below -L, and a NaN that no comparison may move. The
// ranges start and end off the vector width, so the scalar remainders run,
// and the returned max |D|^2 must be the scalar one.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "worker/engine/pair_kernel.h"
#include "worker/engine/particle_sweeps.h"
#include "worker/engine/simd_path.h"

using namespace rheo;
using namespace rheo::engine;

namespace {

constexpr int kN = 37;  // a multiple of neither 4 nor 8

struct Particles {
  std::vector<double> x, y, ux, uy, w, Dx, Dy, fx, fy, tq, m, im, iI;
};

Particles make_particles(double L) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(0.0, L), vel(-0.02, 0.02), force(-0.5, 0.5), disp(-0.3, 0.3),
      mass(0.5, 1.5);
  Particles p;
  for (auto* v : {&p.x, &p.y, &p.ux, &p.uy, &p.w, &p.Dx, &p.Dy, &p.fx, &p.fy, &p.tq, &p.m, &p.im, &p.iI})
    v->resize(kN);
  for (int i = 0; i < kN; ++i) {
    p.x[i] = pos(rng);
    p.y[i] = pos(rng);
    p.ux[i] = vel(rng);
    p.uy[i] = vel(rng);
    p.w[i] = vel(rng);
    p.Dx[i] = disp(rng);
    p.Dy[i] = disp(rng);
    p.fx[i] = force(rng);
    p.fy[i] = force(rng);
    p.tq[i] = force(rng);
    p.m[i] = mass(rng);
    p.im[i] = 1.0 / p.m[i];
    p.iI[i] = 2.0 * p.im[i];
  }
  // The edge cases, at rest with no force so that the drift leaves them
  // where they are (their wrap then sees exactly these values).
  auto still = [&](int i, double x, double y) {
    p.x[i] = x;
    p.y[i] = y;
    p.ux[i] = p.uy[i] = p.fx[i] = p.fy[i] = 0.0;
  };
  still(1, 0.5 * L, -1e-17);             // y + L rounds to L: y kept at 0
  still(4, 0.3 * L, 1.25 * L);           // y above L: y - L, x - offset
  still(6, 0.95 * L, -0.25 * L);         // y below 0: y + L, x + offset beyond L
  still(9, 1.5 * L, 0.5 * L);            // one wrap of x
  still(12, 2.5 * L, 0.5 * L);           // two wraps of x
  still(17, -1e-17, 0.5 * L);            // x + L rounds to L: x kept at 0
  still(21, -1.5 * L, 0.5 * L);          // two wraps of x from below
  still(26, std::numeric_limits<double>::quiet_NaN(), 0.5 * L);  // nothing moves a NaN
  still(33, 0.0, 0.0);                   // the box's corner stays
  still(36, 0.4 * L, 0.6 * L);
  p.Dx[30] = 2.0;                        // the largest displacement, in the vector part
  p.Dx[36] = -2.5;                       // and one larger in the last scalar remainder
  return p;
}

KickDriftArgs kick_args(Particles& p, const LeesEdwardsBox& box, double gdot) {
  KickDriftArgs a{p.x.data(), p.y.data(), p.ux.data(), p.uy.data(), p.w.data(), p.Dx.data(), p.Dy.data(),
                  p.fx.data(), p.fy.data(), p.tq.data(), p.im.data(), p.iI.data(), box};
  a.h = 0.025;
  a.dt = 0.05;
  a.gdot = gdot;
  return a;
}

CloseKickArgs close_args(Particles& p, double gdot) {
  CloseKickArgs a{p.fx.data(), p.fy.data(), p.ux.data(), p.uy.data(), p.w.data(),
                  p.tq.data(), p.m.data(), p.im.data(), p.iI.data()};
  a.zeta = 0.1;
  a.gdot = gdot;
  a.h = 0.025;
  return a;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void check_same(const Particles& got, const Particles& ref) {
  CHECK(same_bits(got.x, ref.x));
  CHECK(same_bits(got.y, ref.y));
  CHECK(same_bits(got.ux, ref.ux));
  CHECK(same_bits(got.uy, ref.uy));
  CHECK(same_bits(got.w, ref.w));
  CHECK(same_bits(got.Dx, ref.Dx));
  CHECK(same_bits(got.Dy, ref.Dy));
  CHECK(same_bits(got.fx, ref.fx));
  CHECK(same_bits(got.fy, ref.fy));
}

// Every case of the two tests below: gdot 0 (the particles at rest stay
// where they are before the wrap, so the wrap's results are known exactly)
// and 1e-3 (the affine drift moves them too), spins on and off, all
// particles and a range with scalar remainders at both ends.
template <class F>
void for_each_case(F&& f) {
  for (double gdot : {0.0, 1e-3})
    for (bool spin : {true, false})
      for (auto [i0, i1] : {std::pair{0, kN}, std::pair{3, 34}}) {
        INFO("gdot " << gdot << ", spin " << spin << ", particles [" << i0 << ", " << i1 << ")");
        f(gdot, spin, i0, i1);
      }
}

// Every path's sweep, run(path, particles) returning its max |D|^2, gives
// the bits of the reference: positions, velocities, forces and the max.
template <class Run>
void check_every_path(const Particles& ref, double ref_max, double L, Run&& run) {
  for (SimdPath path : supported_simd_paths()) {
    INFO("path " << to_string(path));
    Particles got = make_particles(L);
    const double got_max = run(path, got);
    CHECK(std::memcmp(&got_max, &ref_max, sizeof(double)) == 0);
    check_same(got, ref);
  }
}

}  // namespace

TEST_CASE("the particle sweeps give the scalar sweeps' bits on every path, wrap edge cases included",
          "[engine][simd]") {
  const double L = 10.0;
  const LeesEdwardsBox box(L, 3.7);
  for_each_case([&](double gdot, bool spin, int i0, int i1) {
    Particles ref = make_particles(L);
    const double ref_max = kick_drift_for(SimdPath::baseline, spin)(kick_args(ref, box, gdot), i0, i1);
    close_kick_for(SimdPath::baseline, spin)(close_args(ref, gdot), i0, i1);
    if (gdot == 0.0 && i0 == 0) {
      // The scalar sweep itself does what wrap_into_box says.
      CHECK(ref.y[1] == 0.0);
      CHECK(ref.y[4] == 0.25 * L);
      CHECK(ref.x[4] == (0.3 * L - 3.7) + L);
      CHECK(ref.x[6] == (0.95 * L + 3.7) - L);
      CHECK(ref.x[9] == 0.5 * L);
      CHECK(ref.x[12] == 0.5 * L);
      CHECK(ref.x[17] == 0.0);
      CHECK(ref.x[21] == 0.5 * L);
      CHECK(std::isnan(ref.x[26]));
      CHECK(ref_max == 2.5 * 2.5 + ref.Dy[36] * ref.Dy[36]);
    }
    check_every_path(ref, ref_max, L, [&](SimdPath path, Particles& got) {
      const double got_max = kick_drift_for(path, spin)(kick_args(got, box, gdot), i0, i1);
      close_kick_for(path, spin)(close_args(got, gdot), i0, i1);
      return got_max;
    });
  });
}

TEST_CASE("the fused closing kick, kick and drift gives the bits of the two sweeps one after the other",
          "[engine][simd]") {
  const double L = 10.0;
  const LeesEdwardsBox box(L, 3.7);
  for_each_case([&](double gdot, bool spin, int i0, int i1) {
    Particles ref = make_particles(L);
    close_kick_for(SimdPath::baseline, spin)(close_args(ref, gdot), i0, i1);
    const double ref_max = kick_drift_for(SimdPath::baseline, spin)(kick_args(ref, box, gdot), i0, i1);
    // The closing kick added drag to the stored force, and the kick after
    // it used that force: some particle's force changed.
    CHECK_FALSE(same_bits(ref.fx, make_particles(L).fx));
    check_every_path(ref, ref_max, L, [&](SimdPath path, Particles& got) {
      return close_kick_drift_for(path, spin)(close_args(got, gdot), kick_args(got, box, gdot), i0, i1);
    });
  });
}

TEST_CASE("the gathers give the bits of the plain sums over each particle's pairs, signed zeros included",
          "[engine][simd]") {
  // Six particles, seven pairs (owners ascending); records with signed
  // zeros, an exact cancellation and values of mixed size.
  const std::vector<std::int32_t> owner = {0, 0, 1, 2, 2, 3, 4};
  const std::vector<std::int32_t> partner = {1, 3, 2, 3, 5, 5, 5};
  const int n = 6, pairs = static_cast<int>(owner.size());
  std::vector<std::int32_t> start(n + 1, 0), rev_start(n + 1, 0), rev_pair(pairs);
  for (int k = 0; k < pairs; ++k) {
    ++start[owner[k] + 1];
    ++rev_start[partner[k] + 1];
  }
  for (int i = 0; i < n; ++i) {
    start[i + 1] += start[i];
    rev_start[i + 1] += rev_start[i];
  }
  std::vector<std::int32_t> fill(rev_start.begin(), rev_start.end() - 1);
  for (int k = 0; k < pairs; ++k) rev_pair[fill[partner[k]]++] = k;
  const std::vector<double> R = {0.5, 0.7, 0.55, 0.6, 0.65, 0.5};
  std::vector<double> f(kPairForceStride * pairs, 0.0);
  const double values[][3] = {{-0.0, 0.0, -0.0}, {1e-3, -2.5e-17, 3.0}, {0.0, -0.0, 0.0}, {-1e-3, 2.5e-17, -3.0},
                              {7.25, -1.0 / 3.0, 1e-300}, {-0.0, -0.0, -0.0}, {2.0 / 3.0, 5.0, -7.0}};
  for (int k = 0; k < pairs; ++k)
    for (int c = 0; c < 3; ++c) f[kPairForceStride * k + c] = values[k][c];
  for (bool friction : {true, false}) {
    INFO("friction " << friction);
    // The sums as the one-pass scatter loop made them: as partner with the
    // minus sign, then as owner, added at the end.
    std::vector<double> fx(n), fy(n), tq(n, 42.0);
    for (int i = 0; i < n; ++i) {
      double gx = 0.0, gy = 0.0, gt = 0.0, ox = 0.0, oy = 0.0, ot = 0.0;
      for (int q = rev_start[i]; q < rev_start[i + 1]; ++q) {
        const double* r = &f[kPairForceStride * rev_pair[q]];
        gx -= r[0];
        gy -= r[1];
        gt += -(R[i] * r[2]);
      }
      for (int k = start[i]; k < start[i + 1]; ++k) {
        const double* r = &f[kPairForceStride * k];
        ox += r[0];
        oy += r[1];
        ot += -(R[i] * r[2]);
      }
      fx[i] = gx + ox;
      fy[i] = gy + oy;
      if (friction) tq[i] = gt + ot;
    }
    CHECK(std::signbit(fx[5]));  // -0 - 0 - 0 ... + 0: the sign of zero is part of what is compared
    for (SimdPath path : supported_simd_paths()) {
      INFO("path " << to_string(path));
      std::vector<double> gx(n, 9.0), gy(n, 9.0), gt(n, 42.0);
      const PairGatherArgs a{start.data(), rev_start.data(), rev_pair.data(), R.data(), f.data(),
                             gx.data(),    gy.data(),        gt.data()};
      gather_for(path, friction)(a, 0, n);
      CHECK(same_bits(gx, fx));
      CHECK(same_bits(gy, fy));
      CHECK(same_bits(gt, tq));  // without friction the torques are left alone
    }
  }
}
