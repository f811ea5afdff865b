// The vector kernels' loads in place of gathers (pair_kernel_simd.inc): when
// a vector's owners lie within W particles, or its partners in two
// windows of W, the kernel loads particle data in one piece. Here every
// per-particle array fills exactly one page between two inaccessible ones,
// so a load that strays past either end of an array crashes the test, and
// the pairs are chosen to sit on those ends: owners and partner windows
// that fit exactly at index 0 and at n - W, and the cases one particle
// beyond, which must fall back to gathers; for the AVX-512 kernel's windows
// of 8 and the AVX2 kernel's windows of 4. The per-pair arrays end at their
// page's end too, after a scalar remainder of 3 pairs, so no vector load or
// store may run past the range. Every path must give the scalar
// kernel's bits: forces, histories, sliding flags and the sliding energy.
#include <catch2/catch.hpp>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "worker/engine/pair_kernel.h"
#include "worker/engine/simd_path.h"

using namespace rheo;
using namespace rheo::engine;

namespace {

// n doubles filling one page, with an inaccessible page on either side.
class GuardedArray {
 public:
  explicit GuardedArray(std::size_t page) : page_(page) {
    base_ = mmap(nullptr, 3 * page_, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    REQUIRE(base_ != MAP_FAILED);
    REQUIRE(mprotect(static_cast<char*>(base_) + page_, page_, PROT_READ | PROT_WRITE) == 0);
  }
  ~GuardedArray() { munmap(base_, 3 * page_); }
  GuardedArray(const GuardedArray&) = delete;
  GuardedArray& operator=(const GuardedArray&) = delete;
  double* data() const { return reinterpret_cast<double*>(static_cast<char*>(base_) + page_); }

 private:
  std::size_t page_;
  void* base_;
};

struct Output {
  std::vector<double> f, xi;  // f: the pair-force records (F_x, F_y, F_t, 0)
  std::vector<std::uint8_t> sliding;
  double slide = 0.0;
};

}  // namespace

TEST_CASE("the vector kernels' loads stay inside the arrays and give the gathers' bits", "[engine][forces][simd]") {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const int n = static_cast<int>(page / sizeof(double));
  REQUIRE(n >= 64);
  GuardedArray x(page), y(page), ux(page), uy(page), w(page), R(page);
  // A small box, so that many of the listed pairs touch.
  const double L = 3.0;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(0.0, L), vel(-0.01, 0.01), rad(0.5, 0.7);
  for (int i = 0; i < n; ++i) {
    x.data()[i] = pos(rng);
    y.data()[i] = pos(rng);
    ux.data()[i] = vel(rng);
    uy.data()[i] = vel(rng);
    w.data()[i] = vel(rng);
    R.data()[i] = rad(rng);
  }
  // Vectors of 8 pairs (owner ascending), each a case at the arrays' ends.
  std::vector<std::int32_t> owner, partner;
  auto add = [&](std::vector<std::int32_t> o, std::vector<std::int32_t> p) {
    REQUIRE(o.size() == 8);
    REQUIRE(p.size() == 8);
    owner.insert(owner.end(), o.begin(), o.end());
    partner.insert(partner.end(), p.begin(), p.end());
  };
  const int e = n - 8;  // the last window that fits
  // Owners fit exactly at the start; partners in two windows, at 0 and at n - 8.
  add({0, 1, 2, 3, 4, 5, 6, 7}, {0 + 1, 3, e, e + 7, 2, e + 3, 7, e + 1});
  // Owners fit exactly at the end; partners in one window at the start.
  add({e, e + 1, e + 2, e + 3, e + 4, e + 5, e + 6, e + 7}, {0, 1, 2, 3, 4, 5, 6, 7});
  // Owners start one past the last fitting window: gathered.
  add({e + 1, e + 1, e + 2, e + 3, e + 4, e + 5, e + 6, e + 7}, {e, e + 1, e + 2, e + 3, e + 4, e + 5, e + 6, e + 7});
  // Owners spread over 9 particles: gathered. Partners all below 7, so the
  // second window would start at -1: gathered.
  add({10, 10, 11, 12, 14, 15, 17, 18}, {0, 1, 2, 3, 4, 5, 6, 6});
  // Partners in three clusters: gathered.
  add({20, 20, 21, 21, 22, 23, 24, 25}, {30, 31, 100, 101, e + 7, e + 6, 32, 102});
  // Partners at the last window that fits, both windows the same.
  add({30, 31, 32, 33, 34, 35, 36, 37}, {e + 7, e + 6, e + 5, e + 4, e + 3, e + 2, e + 1, e});
  // The AVX2 kernel's vectors are the halves of these (windows of 4). First
  // half: partners all below 3, so its second window would start at -1
  // (gathered); second half: one window that fits exactly at the end.
  const int f = n - 4;
  add({50, 51, 52, 53, 54, 55, 56, 57}, {0, 0, 1, 2, f + 3, f + 2, f, f + 1});
  // First half: the least partner at n - 3, so its first window would end one
  // past the array (gathered); second half: one window that fits exactly at
  // the start.
  add({60, 61, 62, 63, 64, 65, 66, 67}, {f + 1, f + 2, f + 3, f + 3, 3, 0, 2, 1});
  // Both halves: two windows, one at each end of the array, so the blend
  // takes lanes from both loads.
  add({70, 71, 72, 73, 74, 75, 76, 77}, {0, f + 3, 1, f + 2, f, 2, f + 1, 3});
  // Owners: the first half fits at n - 8, the second starts at n - 3 (its
  // load would end one past the array: gathered on AVX2; for AVX-512 the
  // eight fit exactly at the end).
  add({e, e + 1, e + 2, e + 3, f + 1, f + 1, f + 2, f + 3}, {80, 81, 82, 83, 84, 85, 86, 87});
  // Eight pairs 1.45 apart with radii 0.5 + 0.5: none touches, so the
  // frictionless kernels take their early exit (whole vectors of zero records).
  for (int l = 0; l < 8; ++l) {
    x.data()[90 + l] = 0.1;
    x.data()[100 + l] = 0.1 + 1.45;
    y.data()[90 + l] = y.data()[100 + l] = 0.2 + 0.3 * l;
    R.data()[90 + l] = R.data()[100 + l] = 0.5;
  }
  add({90, 91, 92, 93, 94, 95, 96, 97}, {100, 101, 102, 103, 104, 105, 106, 107});
  // A remainder of 3 pairs for the scalar tail.
  owner.insert(owner.end(), {40, 41, 42});
  partner.insert(partner.end(), {e + 7, 0, 43});
  const int pairs = static_cast<int>(owner.size());
  std::vector<double> xi0(pairs);
  std::uniform_real_distribution<double> hist(-0.05, 0.05);
  for (double& h : xi0) h = hist(rng);

  // The per-pair arrays end where their page ends, so a vector that ran
  // past the range would crash.
  REQUIRE(pairs % 8 != 0);
  const int records = kPairForceStride * pairs;
  REQUIRE(records <= n);
  GuardedArray gf(page), gxi(page), gsliding(page);
  auto at_end = [&](const GuardedArray& g, int count) { return g.data() + (n - count); };
  auto run = [&](PairKernel kernel, const PartnerWindows* windows, bool flags = true) {
    double* f = at_end(gf, records);
    double* xi = at_end(gxi, pairs);
    std::fill(f, f + records, -1.0);  // every record lane must be written
    std::copy(xi0.begin(), xi0.end(), xi);
    std::uint8_t* sliding = reinterpret_cast<std::uint8_t*>(gsliding.data()) + (page - pairs);
    std::fill(sliding, sliding + pairs, std::uint8_t{2});
    Output out;
    PairKernelArgs a;
    a.n = n;
    a.x = x.data();
    a.y = y.data();
    a.ux = ux.data();
    a.uy = uy.data();
    a.w = w.data();
    a.R = R.data();
    a.owner = owner.data();
    a.partner = partner.data();
    a.xi = xi;
    a.sliding = flags ? sliding : nullptr;
    a.f = f;
    a.box = LeesEdwardsBox(L, 0.7);
    a.gdot = 1e-3;
    a.p = ContactParams{};
    a.p.mu = 0.1;  // small, so that some contacts slide
    a.hist_dt = 0.05;
    a.windows = windows;
    out.slide = kernel(a, 0, pairs);
    out.f.assign(f, f + records);
    out.xi.assign(xi, xi + pairs);
    out.sliding.assign(sliding, sliding + pairs);
    return out;
  };
  // Every kernel: with and without friction and the dashpot (the frictionless
  // ones store whole vectors of zero records for pairs that do not touch).
  for (auto [friction, dashpot] : {std::pair{true, true}, std::pair{true, false}, std::pair{false, true},
                                   std::pair{false, false}}) {
    INFO("friction " << friction << ", dashpot " << dashpot);
    const Output ref = run(pair_kernel(SimdPath::baseline, friction, dashpot), nullptr);
    int touching = 0, sliding = 0;
    std::vector<bool> touches(pairs);
    for (int k = 0; k < pairs; ++k) {
      const double* rec = &ref.f[kPairForceStride * k];
      touches[k] = rec[0] != 0.0 || rec[1] != 0.0;
      touching += touches[k];
      sliding += ref.sliding[k] == 1;
      CHECK(rec[3] == 0.0);
      if (!touches[k]) CHECK(rec[2] == 0.0);
    }
    INFO("touching " << touching << " of " << pairs << ", sliding " << sliding);
    CHECK(touching >= pairs / 4);
    if (friction) CHECK(sliding >= 1);
    // Some vectors touch nowhere (the eight pairs placed apart above).
    int untouched = 0;
    for (int v = 0; v + 4 <= pairs; v += 4)
      untouched += !(touches[v] || touches[v + 1] || touches[v + 2] || touches[v + 3]);
    CHECK(untouched >= 1);
    for (SimdPath path : supported_simd_paths()) {
      // Windows found per vector, and found once for the list beforehand (as
      // ContactPass does per list build): the same loads, so the same bits.
      const int width = pair_kernel_width(path);
      std::vector<PartnerWindows> found(pairs / std::max(width, 1) + 1);
      if (width > 1) {
        find_partner_windows(partner.data(), 0, pairs, n, width, found.data());
        // Some of the vectors above load their partners in place, some gather.
        int in_place = 0;
        for (int v = 0; v < pairs / width; ++v) in_place += found[v].lo >= 0;
        CHECK(in_place >= 3);
        CHECK(in_place < pairs / width);
      }
      for (const PartnerWindows* windows : {static_cast<const PartnerWindows*>(nullptr), static_cast<const PartnerWindows*>(found.data())}) {
        INFO("path " << to_string(path) << (windows ? ", windows found beforehand" : ", windows per vector"));
        const Output got = run(pair_kernel(path, friction, dashpot), windows);
        CHECK(std::memcmp(got.f.data(), ref.f.data(), records * sizeof(double)) == 0);
        CHECK(std::memcmp(got.xi.data(), ref.xi.data(), pairs * sizeof(double)) == 0);
        CHECK(got.sliding == ref.sliding);
        CHECK(std::memcmp(&got.slide, &ref.slide, sizeof(double)) == 0);
      }
      // Without the sliding flags: the same forces, histories and energy, and
      // the flags' array untouched (filled with 2 before each run).
      INFO("path " << to_string(path) << ", no sliding flags");
      const Output bare = run(pair_kernel(path, friction, dashpot), found.data(), false);
      CHECK(std::memcmp(bare.f.data(), ref.f.data(), records * sizeof(double)) == 0);
      CHECK(std::memcmp(bare.xi.data(), ref.xi.data(), pairs * sizeof(double)) == 0);
      CHECK(std::memcmp(&bare.slide, &ref.slide, sizeof(double)) == 0);
      CHECK(bare.sliding == std::vector<std::uint8_t>(pairs, 2));
    }
  }
}

TEST_CASE("partner windows: two windows of W, found per vector of W pairs", "[engine][forces][simd]") {
  const int n = 100;
  // W = 8: partners {1, 3, 90, 97, 2, 93, 7, 91}: from 1 (lanes 0 - 7) and
  // up to 97 (from 90: lanes 8 - 15).
  // Then partners 0 - 6 and 6: the second window would start at -1.
  // Then three clusters. Then the last window that fits, 92 - 99.
  const std::vector<std::int32_t> partner = {1, 3, 90, 97, 2, 93, 7, 91,  0, 1, 2, 3, 4, 5, 6, 6,
                                             30, 31, 60, 61, 99, 98, 32, 62, 99, 98, 97, 96, 95, 94, 93, 92, 5};
  std::vector<PartnerWindows> w(5);
  find_partner_windows(partner.data(), 0, static_cast<int>(partner.size()), n, 8, w.data());
  CHECK(w[0].lo == 1);
  CHECK(w[0].hi == 97);
  const std::vector<int> lanes0(w[0].lane, w[0].lane + 8);
  CHECK(lanes0 == std::vector<int>{0, 2, 8, 15, 1, 11, 6, 9});
  CHECK(w[1].lo < 0);
  CHECK(w[2].lo < 0);
  CHECK(w[3].lo == 92);
  CHECK(w[3].lane[0] == 7);  // 99 - 92, in the first window (both windows are the same)
  // A range from pair 3: its full vectors start at pairs 3 and 11 (entries
  // 3 / 8 = 0 and 11 / 8 = 1). Pairs 3 - 10, {97, 2, 93, 7, 91, 0, 1, 2}: from
  // 0 and up to 97; pairs 11 - 18, {3, 4, 5, 6, 6, 30, 31, 60}: 30 and 31
  // lie in neither window.
  std::vector<PartnerWindows> v(5);
  find_partner_windows(partner.data(), 3, 20, n, 8, v.data());
  CHECK(v[0].lo == 0);
  CHECK(v[0].hi == 97);
  CHECK(v[1].lo < 0);
  // W = 4 (AVX2): {5, 50, 7, 48} from 5 and up to 50 (from 47); {5, 9, 6, 7}
  // from 5 (lanes 0 - 3) and up to 9 (from 6: 9 is its lane 3, so 4 + 3);
  // {1, 3, 90, 97}: 90 is neither in 1 - 4 nor in 94 - 97.
  const std::vector<std::int32_t> four = {5, 50, 7, 48, 5, 9, 6, 7, 1, 3, 90, 97};
  std::vector<PartnerWindows> u(4);
  find_partner_windows(four.data(), 0, 12, n, 4, u.data());
  CHECK(u[0].lo == 5);
  CHECK(u[0].hi == 50);
  CHECK(std::vector<int>(u[0].lane, u[0].lane + 4) == std::vector<int>{0, 7, 2, 5});
  CHECK(std::vector<int>(u[1].lane, u[1].lane + 4) == std::vector<int>{0, 7, 1, 2});
  CHECK(u[2].lo < 0);
}
