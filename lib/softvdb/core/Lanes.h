#pragma once
/// @file Lanes.h
/// @brief Doubles in vector registers, for the exact field's hot loops: SSE2
/// (2 lanes, every x86-64 CPU), AVX (4) and AVX-512 (8), with the operators
/// the kernel units' valueLanes use. Each lane rounds exactly as the scalar
/// code does: IEEE add, subtract, multiply, divide and square root are
/// correctly rounded at every width, and nothing here fuses a multiply with
/// an add (the build passes -ffp-contract=off, and the AVX functions do not
/// enable FMA). So a loop written once over these types gives the scalar
/// loop's bits on every path.
///
/// Include this only in the .cpp files that run the lanes: the AVX types'
/// functions carry a target attribute and must be inlined into functions
/// that carry it too (SOFTVDB_AVX_FUNCTION, SOFTVDB_AVX512_FUNCTION).

#if defined(__x86_64__)

#include <immintrin.h>

#include <cstdint>

#define SOFTVDB_LANE_INLINE [[gnu::always_inline]] inline
#define SOFTVDB_AVX_INLINE [[gnu::target("avx")]] inline
#define SOFTVDB_AVX512_INLINE [[gnu::target("avx512f")]] inline
/// For the non-inline functions that run the AVX or AVX-512 lanes.
#define SOFTVDB_AVX_FUNCTION [[gnu::target("avx"), gnu::flatten]]
#define SOFTVDB_AVX512_FUNCTION [[gnu::target("avx512f"), gnu::flatten]]

/// A double with lanes on either side of +, - and *: broadcast, then the
/// lane operator (the same for every width but for its target attribute).
#define SOFTVDB_LANE_SCALAR_OPERATORS(INLINE, D)                                                                       \
    INLINE D operator+(double a, D b) { return D(a) + b; }                                                             \
    INLINE D operator-(double a, D b) { return D(a) - b; }                                                             \
    INLINE D operator*(double a, D b) { return D(a) * b; }                                                             \
    INLINE D operator+(D a, double b) { return a + D(b); }                                                             \
    INLINE D operator-(D a, double b) { return a - D(b); }                                                             \
    INLINE D operator*(D a, double b) { return a * D(b); }

namespace softvdb::lanes {

// ---- SSE2: two lanes ------------------------------------------------------

struct Mask2
{
    __m128d v;
};
struct D2
{
    static constexpr int kWidth = 2;
    __m128d v;
    SOFTVDB_LANE_INLINE D2() = default;
    SOFTVDB_LANE_INLINE explicit D2(__m128d x)
        : v(x)
    {}
    SOFTVDB_LANE_INLINE D2(double x)
        : v(_mm_set1_pd(x))
    {}
    /// first, first + 1, ...
    SOFTVDB_LANE_INLINE static D2 iota(double first) { return D2(_mm_setr_pd(first, first + 1.0)); }
    SOFTVDB_LANE_INLINE static D2 load(const double* p) { return D2(_mm_loadu_pd(p)); }
    SOFTVDB_LANE_INLINE void store(double* p) const { _mm_storeu_pd(p, v); }
};
SOFTVDB_LANE_INLINE D2 operator+(D2 a, D2 b) { return D2(_mm_add_pd(a.v, b.v)); }
SOFTVDB_LANE_INLINE D2 operator-(D2 a, D2 b) { return D2(_mm_sub_pd(a.v, b.v)); }
SOFTVDB_LANE_INLINE D2 operator*(D2 a, D2 b) { return D2(_mm_mul_pd(a.v, b.v)); }
SOFTVDB_LANE_INLINE D2 operator/(D2 a, D2 b) { return D2(_mm_div_pd(a.v, b.v)); }
SOFTVDB_LANE_SCALAR_OPERATORS(SOFTVDB_LANE_INLINE, D2)
SOFTVDB_LANE_INLINE D2 sqrt(D2 a) { return D2(_mm_sqrt_pd(a.v)); }
SOFTVDB_LANE_INLINE Mask2 operator<(D2 a, D2 b) { return {_mm_cmplt_pd(a.v, b.v)}; }
SOFTVDB_LANE_INLINE Mask2 operator<=(D2 a, D2 b) { return {_mm_cmple_pd(a.v, b.v)}; }
SOFTVDB_LANE_INLINE Mask2 operator<(D2 a, double b) { return a < D2(b); }
SOFTVDB_LANE_INLINE Mask2 operator!=(D2 a, D2 b) { return {_mm_cmpneq_pd(a.v, b.v)}; }
SOFTVDB_LANE_INLINE Mask2 operator>=(D2 a, double b) { return {_mm_cmpge_pd(a.v, _mm_set1_pd(b))}; }
SOFTVDB_LANE_INLINE Mask2 operator<=(D2 a, double b) { return {_mm_cmple_pd(a.v, _mm_set1_pd(b))}; }
SOFTVDB_LANE_INLINE Mask2 operator>(D2 a, double b) { return {_mm_cmpgt_pd(a.v, _mm_set1_pd(b))}; }
SOFTVDB_LANE_INLINE Mask2 operator&(Mask2 a, Mask2 b) { return {_mm_and_pd(a.v, b.v)}; }
SOFTVDB_LANE_INLINE Mask2 operator|(Mask2 a, Mask2 b) { return {_mm_or_pd(a.v, b.v)}; }
SOFTVDB_LANE_INLINE unsigned bits(Mask2 m) { return unsigned(_mm_movemask_pd(m.v)); }
SOFTVDB_LANE_INLINE D2 select(Mask2 m, D2 a, D2 b)
{
    return D2(_mm_or_pd(_mm_and_pd(m.v, a.v), _mm_andnot_pd(m.v, b.v)));
}
/// Each lane rounded to float (round to nearest, as a scalar cast) and
/// stored where its bit of `lanes` is set; the other floats stay as they are.
SOFTVDB_LANE_INLINE void storeFloats(float* out, D2 a, unsigned lanes)
{
    const __m128i set =
        _mm_cmpgt_epi32(_mm_and_si128(_mm_set1_epi32(int(lanes)), _mm_setr_epi32(1, 2, 0, 0)), _mm_setzero_si128());
    const __m128 keep = _mm_castsi128_ps(set);
    // 64-bit loads and stores of unaligned type: `out` is only float-aligned.
    const __m128 old = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(out)));
    const __m128 merged = _mm_or_ps(_mm_and_ps(keep, _mm_cvtpd_ps(a.v)), _mm_andnot_ps(keep, old));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm_castps_si128(merged));
}
/// out[i] += float(a_i) where bit i of `lanes` is set, in float as a scalar
/// `out[i] += float(x)`; the other floats get + 0.0f, which leaves every float
/// but -0 as it is.
SOFTVDB_LANE_INLINE void addFloats(float* out, D2 a, unsigned lanes)
{
    const __m128i set =
        _mm_cmpgt_epi32(_mm_and_si128(_mm_set1_epi32(int(lanes)), _mm_setr_epi32(1, 2, 0, 0)), _mm_setzero_si128());
    const __m128 term = _mm_and_ps(_mm_castsi128_ps(set), _mm_cvtpd_ps(a.v));
    const __m128 old = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(out)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm_castps_si128(_mm_add_ps(old, term)));
}

// ---- AVX: four lanes ------------------------------------------------------

struct Mask4
{
    __m256d v;
};
struct D4
{
    static constexpr int kWidth = 4;
    __m256d v;
    SOFTVDB_AVX_INLINE D4() = default;
    SOFTVDB_AVX_INLINE explicit D4(__m256d x)
        : v(x)
    {}
    SOFTVDB_AVX_INLINE D4(double x)
        : v(_mm256_set1_pd(x))
    {}
    SOFTVDB_AVX_INLINE static D4 iota(double first)
    {
        return D4(_mm256_setr_pd(first, first + 1.0, first + 2.0, first + 3.0));
    }
    SOFTVDB_AVX_INLINE static D4 load(const double* p) { return D4(_mm256_loadu_pd(p)); }
    SOFTVDB_AVX_INLINE void store(double* p) const { _mm256_storeu_pd(p, v); }
};
SOFTVDB_AVX_INLINE D4 operator+(D4 a, D4 b) { return D4(_mm256_add_pd(a.v, b.v)); }
SOFTVDB_AVX_INLINE D4 operator-(D4 a, D4 b) { return D4(_mm256_sub_pd(a.v, b.v)); }
SOFTVDB_AVX_INLINE D4 operator*(D4 a, D4 b) { return D4(_mm256_mul_pd(a.v, b.v)); }
SOFTVDB_AVX_INLINE D4 operator/(D4 a, D4 b) { return D4(_mm256_div_pd(a.v, b.v)); }
SOFTVDB_LANE_SCALAR_OPERATORS(SOFTVDB_AVX_INLINE, D4)
SOFTVDB_AVX_INLINE D4 sqrt(D4 a) { return D4(_mm256_sqrt_pd(a.v)); }
SOFTVDB_AVX_INLINE Mask4 operator<(D4 a, D4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
SOFTVDB_AVX_INLINE Mask4 operator<=(D4 a, D4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
SOFTVDB_AVX_INLINE Mask4 operator<(D4 a, double b) { return a < D4(b); }
SOFTVDB_AVX_INLINE Mask4 operator!=(D4 a, D4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_NEQ_UQ)}; }
SOFTVDB_AVX_INLINE Mask4 operator>=(D4 a, double b) { return {_mm256_cmp_pd(a.v, _mm256_set1_pd(b), _CMP_GE_OQ)}; }
SOFTVDB_AVX_INLINE Mask4 operator<=(D4 a, double b) { return {_mm256_cmp_pd(a.v, _mm256_set1_pd(b), _CMP_LE_OQ)}; }
SOFTVDB_AVX_INLINE Mask4 operator>(D4 a, double b) { return {_mm256_cmp_pd(a.v, _mm256_set1_pd(b), _CMP_GT_OQ)}; }
SOFTVDB_AVX_INLINE Mask4 operator&(Mask4 a, Mask4 b) { return {_mm256_and_pd(a.v, b.v)}; }
SOFTVDB_AVX_INLINE Mask4 operator|(Mask4 a, Mask4 b) { return {_mm256_or_pd(a.v, b.v)}; }
SOFTVDB_AVX_INLINE unsigned bits(Mask4 m) { return unsigned(_mm256_movemask_pd(m.v)); }
/// Bitwise, not blendv: GCC 12 folds _mm256_blendv_pd on a comparison's
/// mask into a generic conditional that it lowers, in these target("avx")
/// functions, to a test and branch per lane. A comparison's lanes are all
/// ones or all zeros, so and/andnot/or picks the same bits.
SOFTVDB_AVX_INLINE D4 select(Mask4 m, D4 a, D4 b)
{
    return D4(_mm256_or_pd(_mm256_and_pd(m.v, a.v), _mm256_andnot_pd(m.v, b.v)));
}
SOFTVDB_AVX_INLINE void storeFloats(float* out, D4 a, unsigned lanes)
{
    const __m128i set =
        _mm_cmpgt_epi32(_mm_and_si128(_mm_set1_epi32(int(lanes)), _mm_setr_epi32(1, 2, 4, 8)), _mm_setzero_si128());
    const __m128 keep = _mm_castsi128_ps(set); // bitwise, as select
    _mm_storeu_ps(out, _mm_or_ps(_mm_and_ps(keep, _mm256_cvtpd_ps(a.v)), _mm_andnot_ps(keep, _mm_loadu_ps(out))));
}
SOFTVDB_AVX_INLINE void addFloats(float* out, D4 a, unsigned lanes)
{
    const __m128i set =
        _mm_cmpgt_epi32(_mm_and_si128(_mm_set1_epi32(int(lanes)), _mm_setr_epi32(1, 2, 4, 8)), _mm_setzero_si128());
    const __m128 term = _mm_and_ps(_mm_castsi128_ps(set), _mm256_cvtpd_ps(a.v));
    _mm_storeu_ps(out, _mm_add_ps(_mm_loadu_ps(out), term));
}

// ---- AVX-512: eight lanes -------------------------------------------------
// (The zero-masked sqrt: the plain one starts from GCC 12's _mm512_undefined,
// which -Wmaybe-uninitialized flags.)

struct Mask8
{
    __mmask8 v;
};
struct D8
{
    static constexpr int kWidth = 8;
    __m512d v;
    SOFTVDB_AVX512_INLINE D8() = default;
    SOFTVDB_AVX512_INLINE explicit D8(__m512d x)
        : v(x)
    {}
    SOFTVDB_AVX512_INLINE D8(double x)
        : v(_mm512_set1_pd(x))
    {}
    SOFTVDB_AVX512_INLINE static D8 iota(double first)
    {
        return D8(_mm512_setr_pd(first, first + 1.0, first + 2.0, first + 3.0, first + 4.0, first + 5.0, first + 6.0,
                                 first + 7.0));
    }
    SOFTVDB_AVX512_INLINE static D8 load(const double* p) { return D8(_mm512_loadu_pd(p)); }
    SOFTVDB_AVX512_INLINE void store(double* p) const { _mm512_storeu_pd(p, v); }
};
SOFTVDB_AVX512_INLINE D8 operator+(D8 a, D8 b) { return D8(_mm512_add_pd(a.v, b.v)); }
SOFTVDB_AVX512_INLINE D8 operator-(D8 a, D8 b) { return D8(_mm512_sub_pd(a.v, b.v)); }
SOFTVDB_AVX512_INLINE D8 operator*(D8 a, D8 b) { return D8(_mm512_mul_pd(a.v, b.v)); }
SOFTVDB_AVX512_INLINE D8 operator/(D8 a, D8 b) { return D8(_mm512_div_pd(a.v, b.v)); }
SOFTVDB_LANE_SCALAR_OPERATORS(SOFTVDB_AVX512_INLINE, D8)
SOFTVDB_AVX512_INLINE D8 sqrt(D8 a) { return D8(_mm512_maskz_sqrt_pd(0xff, a.v)); }
SOFTVDB_AVX512_INLINE Mask8 operator<(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
SOFTVDB_AVX512_INLINE Mask8 operator<=(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
SOFTVDB_AVX512_INLINE Mask8 operator<(D8 a, double b) { return a < D8(b); }
SOFTVDB_AVX512_INLINE Mask8 operator!=(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
SOFTVDB_AVX512_INLINE Mask8 operator>=(D8 a, double b)
{
    return {_mm512_cmp_pd_mask(a.v, _mm512_set1_pd(b), _CMP_GE_OQ)};
}
SOFTVDB_AVX512_INLINE Mask8 operator<=(D8 a, double b)
{
    return {_mm512_cmp_pd_mask(a.v, _mm512_set1_pd(b), _CMP_LE_OQ)};
}
SOFTVDB_AVX512_INLINE Mask8 operator>(D8 a, double b)
{
    return {_mm512_cmp_pd_mask(a.v, _mm512_set1_pd(b), _CMP_GT_OQ)};
}
SOFTVDB_AVX512_INLINE Mask8 operator&(Mask8 a, Mask8 b) { return {__mmask8(a.v & b.v)}; }
SOFTVDB_AVX512_INLINE Mask8 operator|(Mask8 a, Mask8 b) { return {__mmask8(a.v | b.v)}; }
SOFTVDB_AVX512_INLINE unsigned bits(Mask8 m) { return unsigned(m.v); }
SOFTVDB_AVX512_INLINE D8 select(Mask8 m, D8 a, D8 b) { return D8(_mm512_mask_blend_pd(m.v, b.v, a.v)); }
SOFTVDB_AVX512_INLINE void storeFloats(float* out, D8 a, unsigned lanes)
{
    _mm256_storeu_ps(out, _mm512_mask_cvtpd_ps(_mm256_loadu_ps(out), __mmask8(lanes), a.v));
}
SOFTVDB_AVX512_INLINE void addFloats(float* out, D8 a, unsigned lanes)
{
    _mm256_storeu_ps(out, _mm256_add_ps(_mm256_loadu_ps(out), _mm512_maskz_cvtpd_ps(__mmask8(lanes), a.v)));
}

} // namespace softvdb::lanes

#endif
