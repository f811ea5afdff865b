// The AVX-512 vector traits V (8 doubles, AVX-512F only) over which the
// engine's vector code is written once (pair_kernel_simd.inc,
// particle_sweeps_simd.inc): loads, stores, arithmetic, comparisons to lane
// masks, masked blends, and the pair kernel's gathers and in-place loads.
// Included inside a GCC target region for AVX-512F and an anonymous
// namespace; no includes: the includer provides <immintrin.h>, <cstdint> and
// worker/engine/partner_windows.h.

struct V {
  using D = __m512d;
  using M = __mmask8;
  static constexpr int W = 8;
  static D set1(double a) { return _mm512_set1_pd(a); }
  static D zero() { return _mm512_setzero_pd(); }
  static D load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, D v) { _mm512_storeu_pd(p, v); }
  static D gather(const double* base, const std::int32_t* idx) {
    return _mm512_mask_i32gather_pd(zero(), 0xFF, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)), base, 8);
  }
  // Lane l takes element idx[l] - o0 (0 .. 7) of a contiguous load. (A
  // span of 16 from two loads and _mm512_permutex2var_pd measured 6 % slower
  // at N = 2500 and no faster at N = 10000.)
  using I = __m512i;
  static I local_index(const std::int32_t* idx, std::int32_t o0) {
    return _mm512_cvtepi32_epi64(
        _mm256_sub_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)), _mm256_set1_epi32(o0)));
  }
  static constexpr int kSpan = 8;
  static D span_permute(const double* p, I i) { return _mm512_permutexvar_pd(i, _mm512_loadu_pd(p)); }
  // The partners j of a vector in [lo, lo + 8) or [hi - 7, hi], lo and hi
  // their least and largest: lane l takes j - lo from the first window, or
  // 8 + j - (hi - 7) from the second.
  struct Windows {
    bool ok = false;
    std::int32_t lo = 0, hi7 = 0;
    __m512i idx;
  };
  static Windows windows_from(const PartnerWindows& h) {
    Windows w;
    w.ok = h.lo >= 0;
    w.lo = h.lo;
    w.hi7 = h.hi - 7;
    w.idx = _mm512_cvtepu8_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(h.lane)));
    return w;
  }
  static D windows_permute(const double* base, const Windows& w) {
    return _mm512_permutex2var_pd(_mm512_loadu_pd(base + w.lo), w.idx, _mm512_loadu_pd(base + w.hi7));
  }
  static D add(D a, D b) { return _mm512_add_pd(a, b); }
  static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
  static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
  static D div(D a, D b) { return _mm512_div_pd(a, b); }
  static D sqrt(D a) { return _mm512_sqrt_pd(a); }
  static D max(D a, D b) { return _mm512_max_pd(a, b); }
  // Sign-bit logic through the integer unit (AVX-512F has no and/or on pd).
  static __m512i sign() { return _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ull)); }
  static D abs(D a) { return _mm512_castsi512_pd(_mm512_andnot_si512(sign(), _mm512_castpd_si512(a))); }
  static D copysign(D mag, D s) {
    return _mm512_castsi512_pd(_mm512_or_si512(_mm512_andnot_si512(sign(), _mm512_castpd_si512(mag)),
                                               _mm512_and_si512(sign(), _mm512_castpd_si512(s))));
  }
  static M gt(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static M lt(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static M ge(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ); }
  static M nge(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_NGE_UQ); }
  static M neq(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
  static M mand(M a, M b) { return static_cast<M>(a & b); }
  static M mandnot(M a, M b) { return static_cast<M>(~a & b); }
  static D blend(M m, D a, D b) { return _mm512_mask_blend_pd(m, a, b); }  // m ? b : a
  static D zero_unless(M m, D a) { return _mm512_maskz_mov_pd(m, a); }
  // m ? a + b : a and m ? a - b : a, as one masked instruction each.
  static D add_where(M m, D a, D b) { return _mm512_mask_add_pd(a, m, a, b); }
  static D sub_where(M m, D a, D b) { return _mm512_mask_sub_pd(a, m, a, b); }
  static unsigned bits(M m) { return static_cast<unsigned>(m); }
  // The pair-force records (F_x, F_y, F_t, 0) of the W lanes, to p[0 .. 4W):
  // fx and fy interleaved by two permutations, then ft put in and lane 3
  // of each record zeroed by four.
  static void store_pair_forces(double* p, D fx, D fy, D ft) {
    const D lo = _mm512_permutex2var_pd(fx, _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), fy);
    const D hi = _mm512_permutex2var_pd(fx, _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15), fy);
    const __mmask8 rec = 0x77;
    _mm512_storeu_pd(p, _mm512_maskz_permutex2var_pd(rec, lo, _mm512_setr_epi64(0, 1, 8, 0, 2, 3, 9, 0), ft));
    _mm512_storeu_pd(p + 8, _mm512_maskz_permutex2var_pd(rec, lo, _mm512_setr_epi64(4, 5, 10, 0, 6, 7, 11, 0), ft));
    _mm512_storeu_pd(p + 16, _mm512_maskz_permutex2var_pd(rec, hi, _mm512_setr_epi64(0, 1, 12, 0, 2, 3, 13, 0), ft));
    _mm512_storeu_pd(p + 24, _mm512_maskz_permutex2var_pd(rec, hi, _mm512_setr_epi64(4, 5, 14, 0, 6, 7, 15, 0), ft));
  }
};
