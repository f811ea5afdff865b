// The portable contact-pair kernel (pair_kernel.h): the plain path off
// x86-64 and the baseline path on it, and the remainder loop of the vector
// kernels.
#include <algorithm>
#include <cmath>

#include "worker/engine/pair_kernel.h"

namespace rheo::engine {

template <bool Friction, bool Dashpot>
double pair_kernel_scalar(const PairKernelArgs& a, int k0, int k1) {
  const LeesEdwardsBox box = a.box;
  const double gdot = a.gdot;
  const double* __restrict x = a.x;
  const double* __restrict y = a.y;
  const double* __restrict ux = a.ux;
  const double* __restrict uy = a.uy;
  const double* __restrict w = a.w;
  const double* __restrict R = a.R;
  const std::int32_t* __restrict owner = a.owner;
  const std::int32_t* __restrict partner = a.partner;
  double* __restrict xi = a.xi;
  std::uint8_t* __restrict sliding = a.sliding;
  double* __restrict f = a.f;
  double slide = 0.0;
  for (int k = k0; k < k1; ++k) {
    const int i = owner[k], j = partner[k];
    double dx = x[i] - x[j], dy = y[i] - y[j];
    minimum_image(box, dx, dy);
    const double sum_r = R[i] + R[j];
    const double r2 = dx * dx + dy * dy;
    double* __restrict fk = f + kPairForceStride * k;
    if (r2 >= sum_r * sum_r) {
      fk[0] = 0.0;
      fk[1] = 0.0;
      fk[2] = 0.0;
      fk[3] = 0.0;
      if constexpr (Friction) {
        if (xi[k] != 0.0) {  // the contact opened: its spring energy is dissipated
          slide += opening_energy(a.p, xi[k]);
          xi[k] = 0.0;
        }
        if (sliding != nullptr) sliding[k] = 0;
      }
      continue;
    }
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    double vn = 0.0, vt = 0.0;
    if constexpr (Friction || Dashpot) {
      // v_ij = u_i - u_j + gdot * dy_ij * x_hat with the minimum-image dy.
      const double vx = ux[i] - ux[j] + gdot * dy;
      const double vy = uy[i] - uy[j];
      vn = vx * nx + vy * ny;
      if constexpr (Friction) vt = -vx * ny + vy * nx - (R[i] * w[i] + R[j] * w[j]);
    }
    const ContactForce c =
        contact_force<Friction, Dashpot>(a.p, sum_r - r, vn, vt, Friction ? xi[k] : 0.0, a.hist_dt);
    pair_force(c.fn, c.ft, nx, ny, fk[0], fk[1]);  // on the owner; opposite on the partner
    fk[2] = Friction ? c.ft : 0.0;
    fk[3] = 0.0;
    if constexpr (Friction) {
      xi[k] = c.xi;
      if (sliding != nullptr) sliding[k] = c.sliding;
      slide += c.slide_energy;
    }
  }
  return slide;
}

template double pair_kernel_scalar<true, true>(const PairKernelArgs&, int, int);
template double pair_kernel_scalar<true, false>(const PairKernelArgs&, int, int);
template double pair_kernel_scalar<false, true>(const PairKernelArgs&, int, int);
template double pair_kernel_scalar<false, false>(const PairKernelArgs&, int, int);

PartnerWindows partner_windows_of(const std::int32_t* p, int W, int n) {
  PartnerWindows w;
  std::int32_t lo = p[0], hi = p[0];
  for (int l = 1; l < W; ++l) {
    lo = std::min(lo, p[l]);
    hi = std::max(hi, p[l]);
  }
  if (hi - (W - 1) < 0 || lo + W > n) return w;
  for (int l = 0; l < W; ++l) {
    const std::int32_t d1 = p[l] - lo, d2 = p[l] - (hi - (W - 1));
    if (d1 < W)
      w.lane[l] = static_cast<std::uint8_t>(d1);
    else if (d2 >= 0)  // d2 <= W - 1: hi is the largest
      w.lane[l] = static_cast<std::uint8_t>(W + d2);
    else
      return PartnerWindows{};
  }
  w.lo = lo;
  w.hi = hi;
  return w;
}

void find_partner_windows(const std::int32_t* partner, int k0, int k1, int n, int W, PartnerWindows* out) {
  for (int k = k0; k + W <= k1; k += W) out[k / W] = partner_windows_of(partner + k, W, n);
}

int pair_kernel_width(SimdPath path) {
  if (path == SimdPath::avx512 && pair_kernel_avx512(false, false) != nullptr) return 8;
  if (path == SimdPath::avx2 && pair_kernel_avx2(false, false) != nullptr) return 4;
  return 1;
}

PairKernel pair_kernel(SimdPath path, bool friction, bool dashpot) {
  PairKernel k = nullptr;
  if (path == SimdPath::avx512) k = pair_kernel_avx512(friction, dashpot);
  if (path == SimdPath::avx2) k = pair_kernel_avx2(friction, dashpot);
  if (k != nullptr) return k;
  if (friction) return dashpot ? pair_kernel_scalar<true, true> : pair_kernel_scalar<true, false>;
  return dashpot ? pair_kernel_scalar<false, true> : pair_kernel_scalar<false, false>;
}

}  // namespace rheo::engine
