// The AVX2 vector traits V (4 doubles) over which the engine's vector code
// is written once (pair_kernel_simd.inc, particle_sweeps_simd.inc): loads,
// stores, arithmetic, comparisons to all-ones lanes, blends, and the
// pair kernel's gathers and in-place loads. Included inside a GCC target
// region for AVX2 and an anonymous namespace (nothing compiled for AVX2
// can be merged with baseline code); no includes: the includer provides
// <immintrin.h>, <cstdint> and worker/engine/partner_windows.h.

struct V {
  using D = __m256d;
  using M = __m256d;  // all-ones lanes
  static constexpr int W = 4;
  static D set1(double a) { return _mm256_set1_pd(a); }
  static D zero() { return _mm256_setzero_pd(); }
  static D load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, D v) { _mm256_storeu_pd(p, v); }
  static D gather(const double* base, const std::int32_t* idx) {
    // The masked form with a zero source: the plain one reads an undefined
    // source register (GCC 12 warns about it).
    return _mm256_mask_i32gather_pd(zero(), base, _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx)),
                                    _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
  }
  // Lane l takes element d_l = idx[l] - o0 (0 .. 3) of a contiguous load:
  // as 32-bit halves, 2 d_l and 2 d_l + 1.
  using I = __m256i;
  static I local_index(const std::int32_t* idx, std::int32_t o0) {
    return halves(_mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(idx)), _mm_set1_epi32(o0)));
  }
  static constexpr int kSpan = 4;
  // The partners j of a vector in [lo, lo + 4) or [hi - 3, hi], lo and hi
  // their least and largest. AVX2 has no two-source permutation of doubles:
  // each window is loaded and permuted on its own (lane l takes j - lo, or
  // j - (hi - 3), as 32-bit halves), and a blend picks the second window
  // for the lanes outside the first.
  struct Windows {
    bool ok = false;
    std::int32_t lo = 0, hi3 = 0;
    __m256i i1, i2;
    __m256d second;  // all-ones lanes: from the second window
  };
  static __m256i halves(__m128i d) {
    const __m256i t = _mm256_slli_epi64(_mm256_cvtepi32_epi64(d), 1);
    return _mm256_or_si256(t, _mm256_slli_epi64(_mm256_add_epi64(t, _mm256_set1_epi64x(1)), 32));
  }
  static Windows windows_from(const PartnerWindows& h) {
    Windows w;
    w.ok = h.lo >= 0;
    w.lo = h.lo;
    w.hi3 = h.hi - 3;
    std::int32_t l4;
    __builtin_memcpy(&l4, h.lane, 4);
    const __m128i l = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(l4));
    const __m128i in2 = _mm_cmpgt_epi32(l, _mm_set1_epi32(3));
    w.i1 = halves(l);
    w.i2 = halves(_mm_sub_epi32(l, _mm_set1_epi32(4)));
    w.second = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(in2));
    return w;
  }
  static D windows_permute(const double* base, const Windows& w) {
    return _mm256_blendv_pd(span_permute(base + w.lo, w.i1), span_permute(base + w.hi3, w.i2), w.second);
  }
  static D span_permute(const double* p, I i) {
    return _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(_mm256_loadu_pd(p)), i));
  }
  static D add(D a, D b) { return _mm256_add_pd(a, b); }
  static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
  static D div(D a, D b) { return _mm256_div_pd(a, b); }
  static D sqrt(D a) { return _mm256_sqrt_pd(a); }
  static D max(D a, D b) { return _mm256_max_pd(a, b); }
  static D sign() { return _mm256_set1_pd(-0.0); }
  static D abs(D a) { return _mm256_andnot_pd(sign(), a); }
  static D copysign(D mag, D s) { return _mm256_or_pd(_mm256_andnot_pd(sign(), mag), _mm256_and_pd(sign(), s)); }
  static M gt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static M lt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static M ge(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
  static M nge(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_NGE_UQ); }
  static M neq(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
  static M mand(M a, M b) { return _mm256_and_pd(a, b); }
  static M mandnot(M a, M b) { return _mm256_andnot_pd(a, b); }  // ~a & b
  static D blend(M m, D a, D b) { return _mm256_blendv_pd(a, b, m); }  // m ? b : a
  static D zero_unless(M m, D a) { return _mm256_and_pd(m, a); }
  // m ? a + b : a and m ? a - b : a (the wrap's conditional shifts).
  static D add_where(M m, D a, D b) { return _mm256_blendv_pd(a, _mm256_add_pd(a, b), m); }
  static D sub_where(M m, D a, D b) { return _mm256_blendv_pd(a, _mm256_sub_pd(a, b), m); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }
  // The pair-force records (F_x, F_y, F_t, 0) of the W lanes, to p[0 .. 4W):
  // a 4 x 4 transpose with a zero row.
  static void store_pair_forces(double* p, D fx, D fy, D ft) {
    const D a = _mm256_unpacklo_pd(fx, fy), b = _mm256_unpackhi_pd(fx, fy);  // fx0 fy0 fx2 fy2, fx1 fy1 fx3 fy3
    const D c = _mm256_unpacklo_pd(ft, zero()), d = _mm256_unpackhi_pd(ft, zero());
    _mm256_storeu_pd(p, _mm256_permute2f128_pd(a, c, 0x20));
    _mm256_storeu_pd(p + 4, _mm256_permute2f128_pd(b, d, 0x20));
    _mm256_storeu_pd(p + 8, _mm256_permute2f128_pd(a, c, 0x31));
    _mm256_storeu_pd(p + 12, _mm256_permute2f128_pd(b, d, 0x31));
  }
};
