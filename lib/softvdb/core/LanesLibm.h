#pragma once
/// @file LanesLibm.h
/// @brief pow and exp (core/Libm.h) on the vector lanes of core/Lanes.h,
/// with Libm.cpp's bits in every lane: the same IEEE operations in the same
/// order, and its integer steps (table indices, exponents) done on the lanes'
/// bits. A lane whose argument or result leaves the ordinary range (a zero,
/// a subnormal, an infinity or NaN, a negative base, a result that would
/// overflow or underflow, or lie within 2^-54 of 1) is recomputed by the
/// scalar function, so every lane is the scalar function's answer for every
/// argument. Include only in the .cpp files that run lanes, as Lanes.h. The
/// templates are always inlined: a D4 or D8 returned by an out-of-line copy
/// compiled without AVX would come back in the wrong registers.

#include "softvdb/core/Lanes.h"
#include "softvdb/core/Libm.h"
#include "softvdb/core/LibmTables.h"

#if defined(__x86_64__)

#include <cmath>
#include <cstdint>
#include <cstring>

namespace softvdb::lanes {

// ---- 64-bit integer lanes: the bits of a D's lanes --------------------------
// (AVX-512's masked forms, as Lanes.h's sqrt: the plain ones start from GCC
// 12's _mm512_undefined, which -Wmaybe-uninitialized flags.)

struct I2
{
    __m128i v;
};
/// AVX has no 256-bit integer operations (AVX2 has): two SSE halves.
struct I4
{
    __m128i lo, hi;
};
struct I8
{
    __m512i v;
};

SOFTVDB_LANE_INLINE I2 bitsOf(D2 x) { return {_mm_castpd_si128(x.v)}; }
SOFTVDB_LANE_INLINE D2 fromBits(I2 i) { return D2(_mm_castsi128_pd(i.v)); }
SOFTVDB_LANE_INLINE I2 splatBits(D2, std::uint64_t b) { return {_mm_set1_epi64x(std::int64_t(b))}; }
SOFTVDB_LANE_INLINE I2 operator+(I2 a, I2 b) { return {_mm_add_epi64(a.v, b.v)}; }
SOFTVDB_LANE_INLINE I2 operator-(I2 a, I2 b) { return {_mm_sub_epi64(a.v, b.v)}; }
SOFTVDB_LANE_INLINE I2 operator&(I2 a, I2 b) { return {_mm_and_si128(a.v, b.v)}; }
SOFTVDB_LANE_INLINE I2 operator^(I2 a, I2 b) { return {_mm_xor_si128(a.v, b.v)}; }
template <int N> SOFTVDB_LANE_INLINE I2 shiftRight(I2 a) { return {_mm_srli_epi64(a.v, N)}; }
template <int N> SOFTVDB_LANE_INLINE I2 shiftLeft(I2 a) { return {_mm_slli_epi64(a.v, N)}; }
/// table[index] per lane.
SOFTVDB_LANE_INLINE D2 gather(const double* table, I2 index)
{
    const std::int64_t i0 = _mm_cvtsi128_si64(index.v), i1 = _mm_cvtsi128_si64(_mm_unpackhi_epi64(index.v, index.v));
    return D2(_mm_setr_pd(table[i0], table[i1]));
}
SOFTVDB_LANE_INLINE D2 abs(D2 a) { return D2(_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)); }

SOFTVDB_AVX_INLINE I4 bitsOf(D4 x)
{
    const __m256i i = _mm256_castpd_si256(x.v);
    return {_mm256_castsi256_si128(i), _mm256_extractf128_si256(i, 1)};
}
SOFTVDB_AVX_INLINE D4 fromBits(I4 i)
{
    return D4(_mm256_castsi256_pd(_mm256_insertf128_si256(_mm256_castsi128_si256(i.lo), i.hi, 1)));
}
SOFTVDB_AVX_INLINE I4 splatBits(D4, std::uint64_t b)
{
    const __m128i v = _mm_set1_epi64x(std::int64_t(b));
    return {v, v};
}
SOFTVDB_AVX_INLINE I4 operator+(I4 a, I4 b) { return {_mm_add_epi64(a.lo, b.lo), _mm_add_epi64(a.hi, b.hi)}; }
SOFTVDB_AVX_INLINE I4 operator-(I4 a, I4 b) { return {_mm_sub_epi64(a.lo, b.lo), _mm_sub_epi64(a.hi, b.hi)}; }
SOFTVDB_AVX_INLINE I4 operator&(I4 a, I4 b) { return {_mm_and_si128(a.lo, b.lo), _mm_and_si128(a.hi, b.hi)}; }
SOFTVDB_AVX_INLINE I4 operator^(I4 a, I4 b) { return {_mm_xor_si128(a.lo, b.lo), _mm_xor_si128(a.hi, b.hi)}; }
template <int N> SOFTVDB_AVX_INLINE I4 shiftRight(I4 a) { return {_mm_srli_epi64(a.lo, N), _mm_srli_epi64(a.hi, N)}; }
template <int N> SOFTVDB_AVX_INLINE I4 shiftLeft(I4 a) { return {_mm_slli_epi64(a.lo, N), _mm_slli_epi64(a.hi, N)}; }
SOFTVDB_AVX_INLINE D4 gather(const double* table, I4 index)
{
    const std::int64_t i0 = _mm_cvtsi128_si64(index.lo), i1 = _mm_extract_epi64(index.lo, 1);
    const std::int64_t i2 = _mm_cvtsi128_si64(index.hi), i3 = _mm_extract_epi64(index.hi, 1);
    return D4(_mm256_setr_pd(table[i0], table[i1], table[i2], table[i3]));
}
SOFTVDB_AVX_INLINE D4 abs(D4 a) { return D4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)); }

SOFTVDB_AVX512_INLINE I8 bitsOf(D8 x) { return {_mm512_castpd_si512(x.v)}; }
SOFTVDB_AVX512_INLINE D8 fromBits(I8 i) { return D8(_mm512_castsi512_pd(i.v)); }
SOFTVDB_AVX512_INLINE I8 splatBits(D8, std::uint64_t b) { return {_mm512_set1_epi64(std::int64_t(b))}; }
SOFTVDB_AVX512_INLINE I8 operator+(I8 a, I8 b) { return {_mm512_add_epi64(a.v, b.v)}; }
SOFTVDB_AVX512_INLINE I8 operator-(I8 a, I8 b) { return {_mm512_sub_epi64(a.v, b.v)}; }
SOFTVDB_AVX512_INLINE I8 operator&(I8 a, I8 b) { return {_mm512_and_epi64(a.v, b.v)}; }
SOFTVDB_AVX512_INLINE I8 operator^(I8 a, I8 b) { return {_mm512_xor_epi64(a.v, b.v)}; }
template <int N> SOFTVDB_AVX512_INLINE I8 shiftRight(I8 a) { return {_mm512_maskz_srli_epi64(0xff, a.v, N)}; }
template <int N> SOFTVDB_AVX512_INLINE I8 shiftLeft(I8 a) { return {_mm512_maskz_slli_epi64(0xff, a.v, N)}; }
SOFTVDB_AVX512_INLINE D8 gather(const double* table, I8 index)
{
    return D8(_mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xff, index.v, table, 8));
}
SOFTVDB_AVX512_INLINE D8 abs(D8 a)
{
    return D8(_mm512_castsi512_pd(_mm512_and_epi64(_mm512_castpd_si512(a.v), _mm512_set1_epi64(0x7fffffffffffffff))));
}

// ---- pow and exp ------------------------------------------------------------

namespace detail {

inline const double* expTable() { return reinterpret_cast<const double*>(libm::detail::kExpTable); }
inline const double* powLogTable() { return &libm::detail::kPowLogTable[0].invc; }
static_assert(sizeof(libm::detail::PowLogEntry) == 3 * sizeof(double));

/// The scalar function's answer in the lanes not set in `done`.
template <typename D, typename Scalar> SOFTVDB_LANE_INLINE D finishLanes(D x, D result, unsigned done, Scalar&& f)
{
    alignas(64) double xs[D::kWidth], out[D::kWidth];
    x.store(xs);
    result.store(out);
    for (int l = 0; l < D::kWidth; ++l) {
        if (!(done >> l & 1u)) out[l] = f(xs[l]);
    }
    return D::load(out);
}

/// Libm.cpp's logInline on lanes of positive normal x: hi + tail = log(x).
template <typename D> SOFTVDB_LANE_INLINE D logLanes(D x, D& tail)
{
    using namespace libm::detail;
    const auto ix = bitsOf(x);
    const auto tmp = ix - splatBits(x, 0x3fe6955500000000ULL);
    const auto i = shiftRight<52 - kPowLogTableBits>(tmp) & splatBits(x, kPowLogN - 1);
    // double(k) for k = tmp >> 52 (arithmetic): the biased top 12 bits put
    // under 2^52's exponent, then 2^52 and the bias taken off, exactly.
    const auto kBiased = shiftRight<52>(tmp ^ splatBits(x, 0x8000000000000000ULL));
    const D kd = fromBits(kBiased + bitsOf(D(0x1p52))) - D(0x1p52 + 2048.0);
    const auto iz = ix - (tmp & splatBits(x, 0xfffULL << 52));
    const D z = fromBits(iz);
    const auto entry = i + i + i; // PowLogEntry is three doubles
    const D invc = gather(powLogTable(), entry);
    const D logc = gather(powLogTable(), entry + splatBits(x, 1));
    const D logctail = gather(powLogTable(), entry + splatBits(x, 2));
    const D zhi = fromBits((iz + splatBits(x, 1ULL << 31)) & splatBits(x, ~0ULL << 32));
    const D zlo = z - zhi;
    const D rhi = zhi * invc - 1.0;
    const D rlo = zlo * invc;
    const D r = rhi + rlo;
    const D t1 = kd * kLn2hi + logc;
    const D t2 = t1 + r;
    const D lo1 = kd * kLn2lo + logctail;
    const D lo2 = t1 - t2 + r;
    const double* A = kPowLogPoly;
    const D ar = A[0] * r;
    const D ar2 = r * ar;
    const D ar3 = r * ar2;
    const D arhi = A[0] * rhi;
    const D arhi2 = rhi * arhi;
    const D hi = t2 + arhi2;
    const D lo3 = rlo * (ar + arhi);
    const D lo4 = t2 - hi + arhi2;
    const D p = ar3 * (A[1] + r * A[2] + ar2 * (A[3] + r * A[4] + ar2 * (A[5] + r * A[6])));
    const D lo = lo1 + lo2 + lo3 + lo4 + p;
    const D y = hi + lo;
    tail = hi - y + lo;
    return y;
}

/// Libm.cpp's powExp on lanes, positive sign, for 2^-54 ≤ |x| < 512 (no
/// special case).
template <typename D> SOFTVDB_LANE_INLINE D expLanesCore(D x, D xtail)
{
    using namespace libm::detail;
    const D z = kInvLn2N * x;
    D kd = z + kShift;
    const auto ki = bitsOf(kd);
    kd = kd - kShift;
    D r = x + kd * kNegLn2hiN + kd * kNegLn2loN;
    r = r + xtail;
    const auto idx = shiftLeft<1>(ki & splatBits(x, kExpN - 1));
    const auto top = shiftLeft<52 - kExpTableBits>(ki);
    const D tail = gather(expTable(), idx);
    const auto sbits = bitsOf(gather(expTable(), idx + splatBits(x, 1))) + top;
    const D r2 = r * r;
    const double* C = kExpPoly;
    const D tmp = tail + r + r2 * (C[0] + r * C[1]) + r2 * r2 * (C[2] + r * C[3]);
    const D scale = fromBits(sbits);
    return scale + scale * tmp;
}

/// The lanes where powExp takes its main path: 2^-54 ≤ |x| < 512.
template <typename D> SOFTVDB_LANE_INLINE unsigned expMainPath(D x)
{
    const D a = abs(x);
    return bits((a >= 0x1p-54) & (a < 512.0));
}

inline std::uint64_t bitsOfDouble(double x)
{
    std::uint64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i;
}

} // namespace detail

/// libm::exp in each lane.
template <typename D> SOFTVDB_LANE_INLINE D expLanes(D x)
{
    const D result = detail::expLanesCore(x, D(0.0));
    const unsigned done = detail::expMainPath(x);
    constexpr unsigned kAll = (1u << D::kWidth) - 1;
    if (done == kAll) return result;
    return detail::finishLanes(x, result, done, [](double v) { return libm::exp(v); });
}

/// libm::pow(x, y) in each lane, for one exponent y.
template <typename D> SOFTVDB_LANE_INLINE D powLanes(D x, double y)
{
    const std::uint64_t iy = detail::bitsOfDouble(y);
    const std::uint32_t topy = std::uint32_t(iy >> 52) & 0x7ff;
    constexpr unsigned kAll = (1u << D::kWidth) - 1;
    // |y| < 2^-65, |y| ≥ 2^63, 0, inf or nan: pow's special cases throughout.
    if (topy - 0x3be >= 0x43e - 0x3be) {
        return detail::finishLanes(x, D(0.0), 0u, [y](double v) { return libm::pow(v, y); });
    }
    D lo;
    const D hi = detail::logLanes(x, lo);
    const double yhi = [&] {
        const std::uint64_t b = iy & (~0ULL << 27);
        double v;
        std::memcpy(&v, &b, sizeof v);
        return v;
    }();
    const double ylo = y - yhi;
    const D lhi = fromBits(bitsOf(hi) & splatBits(hi, ~0ULL << 27));
    const D llo = hi - lhi + lo;
    const D ehi = yhi * lhi;
    const D elo = ylo * lhi + y * llo;
    const D result = detail::expLanesCore(ehi, elo);
    // x positive, normal and finite (pow's main path), and ehi in powExp's.
    const unsigned done = bits((x >= 0x1p-1022) & (x < INFINITY)) & detail::expMainPath(ehi);
    if (done == kAll) return result;
    return detail::finishLanes(x, result, done, [y](double v) { return libm::pow(v, y); });
}

} // namespace softvdb::lanes

#endif
