/// @file Libm.cpp
/// @brief pow and exp: a port of Arm's optimized-routines (math/pow.c,
/// math/exp.c and their tables), the algorithm glibc 2.28 and later use,
/// on its code path without fused multiply-adds. Built with
/// -ffp-contract=off, it performs the same IEEE operations on every x86-64
/// CPU, where glibc picks an FMA path or not at run time. Worst-case error
/// 0.54 ULP (pow) and 0.511 ULP (exp), as the originals state. Errno and
/// floating-point exceptions are not raised.
///
/// The original's notice: Copyright (c) 2018-2026, Arm Limited.
/// SPDX-License-Identifier: MIT OR Apache-2.0 WITH LLVM-exception.
/// Permission is hereby granted, free of charge, to any person obtaining a
/// copy of this software and associated documentation files (the
/// "Software"), to deal in the Software without restriction, including
/// without limitation the rights to use, copy, modify, merge, publish,
/// distribute, sublicense, and/or sell copies of the Software, and to permit
/// persons to whom the Software is furnished to do so, subject to the
/// following conditions: The above copyright notice and this permission
/// notice shall be included in all copies or substantial portions of the
/// Software. THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND,
/// EXPRESS OR IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF
/// MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN
/// NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM,
/// DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR
/// OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE
/// USE OR OTHER DEALINGS IN THE SOFTWARE.

#include "softvdb/core/Libm.h"

#include "softvdb/core/LibmTables.h"
#include "softvdb/core/Simd.h"

#include <sleef.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace softvdb::libm {

namespace {

std::uint64_t asUint(double x)
{
    std::uint64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i;
}
double asDouble(std::uint64_t i)
{
    double x;
    std::memcpy(&x, &i, sizeof x);
    return x;
}
std::uint32_t top12(double x) { return std::uint32_t(asUint(x) >> 52); }

using namespace detail;

// ---- pow -------------------------------------------------------------------

/// y + *tail = log(x), the tail about 15 bits more; ix is x's bits, a
/// subnormal normalised with a negative exponent.
double logInline(std::uint64_t ix, double* tail)
{
    constexpr std::uint64_t kOff = 0x3fe6955500000000;
    // x = 2^k z, z in [OFF, 2 OFF) exactly, in one of N subintervals around c.
    const std::uint64_t tmp = ix - kOff;
    const int i = int((tmp >> (52 - kPowLogTableBits)) % kPowLogN);
    const int k = int(std::int64_t(tmp) >> 52); // arithmetic shift
    const std::uint64_t iz = ix - (tmp & 0xfffULL << 52);
    const double z = asDouble(iz);
    const double kd = double(k);
    const double invc = kPowLogTable[i].invc, logc = kPowLogTable[i].logc, logctail = kPowLogTable[i].logctail;
    // r = z/c - 1, exactly: z split so that rhi, rlo and rhi² are exact.
    const double zhi = asDouble((iz + (1ULL << 31)) & (~0ULL << 32));
    const double zlo = z - zhi;
    const double rhi = zhi * invc - 1.0;
    const double rlo = zlo * invc;
    const double r = rhi + rlo;
    // k ln2 + log(c) + r.
    const double t1 = kd * kLn2hi + logc;
    const double t2 = t1 + r;
    const double lo1 = kd * kLn2lo + logctail;
    const double lo2 = t1 - t2 + r;
    const double* A = kPowLogPoly;
    const double ar = A[0] * r; // A[0] = -0.5
    const double ar2 = r * ar;
    const double ar3 = r * ar2;
    const double arhi = A[0] * rhi;
    const double arhi2 = rhi * arhi;
    const double hi = t2 + arhi2;
    const double lo3 = rlo * (ar + arhi);
    const double lo4 = t2 - hi + arhi2;
    // log1p(r) - r - A[0] r².
    const double p = ar3 * (A[1] + r * A[2] + ar2 * (A[3] + r * A[4] + ar2 * (A[5] + r * A[6])));
    const double lo = lo1 + lo2 + lo3 + lo4 + p;
    const double y = hi + lo;
    *tail = hi - y + lo;
    return y;
}

/// scale·(1 + tmp) where it may overflow or underflow: sbits is scale's
/// bits with an exponent that may have wrapped, ki's sign says which way.
double powSpecialCase(double tmp, std::uint64_t sbits, std::uint64_t ki)
{
    if ((ki & 0x80000000) == 0) {
        // k > 0: scale's exponent may have overflowed by at most 460.
        sbits -= 1009ull << 52;
        const double scale = asDouble(sbits);
        const double y = scale + scale * tmp;
        return y * 0x1p1009;
    }
    // k < 0: rounded before it is scaled into the subnormals, so that it is
    // not rounded twice.
    sbits += 1022ull << 52;
    const double scale = asDouble(sbits); // signed
    double y = scale + scale * tmp;
    if (std::fabs(y) < 1.0) {
        const double one = y < 0.0 ? -1.0 : 1.0;
        double lo = scale - y + scale * tmp;
        const double hi = one + y;
        lo = one - hi + y + lo;
        y = (hi + lo) - one;
        if (y == 0.0) y = asDouble(sbits & 0x8000000000000000); // the sign of 0
    }
    return 0x1p-1022 * y;
}

/// sign·exp(x + xtail), |xtail| < 2^-8/N and |xtail| ≤ |x|; signBias is
/// kSignBias (negative) or 0.
double powExp(double x, double xtail, std::uint32_t signBias)
{
    std::uint32_t abstop = top12(x) & 0x7ff;
    if (abstop - top12(0x1p-54) >= top12(512.0) - top12(0x1p-54)) {
        if (abstop - top12(0x1p-54) >= 0x80000000) {
            // Tiny x (0 is common).
            const double one = 1.0 + x;
            return signBias ? -one : one;
        }
        if (abstop >= top12(1024.0)) {
            // inf and nan are handled by the caller.
            const double big = asUint(x) >> 63 ? 0.0 : INFINITY;
            return signBias ? -big : big;
        }
        abstop = 0; // large |x|: powSpecialCase below
    }
    // exp(x) = 2^(k/N) exp(r), x = k ln2/N + r, |r| ≤ ln2/2N.
    const double z = kInvLn2N * x;
    double kd = z + kShift;
    const std::uint64_t ki = asUint(kd);
    kd -= kShift;
    double r = x + kd * kNegLn2hiN + kd * kNegLn2loN;
    r += xtail;
    // 2^(k/N) ≈ scale·(1 + tail).
    const std::uint64_t idx = 2 * (ki % kExpN);
    const std::uint64_t top = (ki + signBias) << (52 - kExpTableBits);
    const double tail = asDouble(kExpTable[idx]);
    const std::uint64_t sbits = kExpTable[idx + 1] + top;
    const double r2 = r * r;
    const double* C = kExpPoly;
    const double tmp = tail + r + r2 * (C[0] + r * C[1]) + r2 * r2 * (C[2] + r * C[3]);
    if (abstop == 0) return powSpecialCase(tmp, sbits, ki);
    const double scale = asDouble(sbits);
    return scale + scale * tmp;
}

/// 0: y is not an integer; 1: an odd one; 2: an even one (iy finite, non-zero).
int checkInt(std::uint64_t iy)
{
    const int e = int(iy >> 52 & 0x7ff);
    if (e < 0x3ff) return 0;
    if (e > 0x3ff + 52) return 2;
    if (iy & ((1ULL << (0x3ff + 52 - e)) - 1)) return 0;
    if (iy & (1ULL << (0x3ff + 52 - e))) return 1;
    return 2;
}

bool zeroInfNan(std::uint64_t i) { return 2 * i - 1 >= 2 * asUint(INFINITY) - 1; }

} // namespace

double pow(double x, double y)
{
    std::uint32_t signBias = 0;
    std::uint64_t ix = asUint(x);
    const std::uint64_t iy = asUint(y);
    std::uint32_t topx = top12(x);
    const std::uint32_t topy = top12(y);
    if (topx - 0x001 >= 0x7ff - 0x001 || (topy & 0x7ff) - 0x3be >= 0x43e - 0x3be) {
        // x < 2^-1022, inf or nan; or |y| < 2^-65, |y| ≥ 2^63 or nan.
        if (zeroInfNan(iy)) {
            if (2 * iy == 0) return 1.0;
            if (ix == asUint(1.0)) return 1.0;
            if (2 * ix > 2 * asUint(INFINITY) || 2 * iy > 2 * asUint(INFINITY)) return x + y;
            if (2 * ix == 2 * asUint(1.0)) return 1.0;
            if ((2 * ix < 2 * asUint(1.0)) == !(iy >> 63)) return 0.0; // |x| < 1, y = inf or |x| > 1, y = -inf
            return y * y;
        }
        if (zeroInfNan(ix)) {
            double x2 = x * x;
            if (ix >> 63 && checkInt(iy) == 1) x2 = -x2;
            return iy >> 63 ? 1.0 / x2 : x2;
        }
        // x and y finite and non-zero.
        if (ix >> 63) {
            const int yint = checkInt(iy);
            if (yint == 0) return std::numeric_limits<double>::quiet_NaN();
            if (yint == 1) signBias = kSignBias;
            ix &= 0x7fffffffffffffff;
            topx &= 0x7ff;
        }
        if ((topy & 0x7ff) - 0x3be >= 0x43e - 0x3be) {
            if (ix == asUint(1.0)) return 1.0;
            if ((topy & 0x7ff) < 0x3be) return ix > asUint(1.0) ? 1.0 + y : 1.0 - y; // |y| tiny
            return (ix > asUint(1.0)) == (topy < 0x800) ? INFINITY : 0.0;
        }
        if (topx == 0) {
            // A subnormal x, normalised so that its exponent is negative.
            ix = asUint(x * 0x1p52);
            ix &= 0x7fffffffffffffff;
            ix -= 52ULL << 52;
        }
    }
    double lo;
    const double hi = logInline(ix, &lo);
    const double yhi = asDouble(iy & (~0ULL << 27));
    const double ylo = y - yhi;
    const double lhi = asDouble(asUint(hi) & (~0ULL << 27));
    const double llo = hi - lhi + lo;
    const double ehi = yhi * lhi;
    const double elo = ylo * lhi + y * llo; // |elo| < |ehi| 2^-25
    return powExp(ehi, elo, signBias);
}

double exp(double x)
{
    // pow's exponential with no tail and a positive sign: exp.c's own
    // operations (adding a zero tail changes no bits, and its special case
    // is pow's for a positive result), so only inf and nan need answers here.
    if ((top12(x) & 0x7ff) >= top12(INFINITY)) return asUint(x) == asUint(-INFINITY) ? 0.0 : 1.0 + x;
    return powExp(x, 0.0, 0);
}

// SLEEF's "cinz" functions: no FMA, the same bits from every build of them
// (scalar and vector); within 1 ULP.
double log(double x) { return Sleef_cinz_logd1_u10purec(x); }
double sin(double x) { return Sleef_cinz_sind1_u10purec(x); }
double cos(double x) { return Sleef_cinz_cosd1_u10purec(x); }
double tan(double x) { return Sleef_cinz_tand1_u10purec(x); }
double atan(double x) { return Sleef_cinz_atand1_u10purec(x); }

#if defined(__x86_64__)
// sleef.h declares its AVX and AVX-512 builds only to a translation unit
// compiled for them; these are the few called here, with their signatures.
extern "C" {
[[gnu::target("avx")]] __m256d Sleef_cinz_sind4_u10avx(__m256d);
[[gnu::target("avx")]] __m256d Sleef_cinz_cosd4_u10avx(__m256d);
[[gnu::target("avx512f")]] __m512d Sleef_cinz_sind8_u10avx512fnofma(__m512d);
[[gnu::target("avx512f")]] __m512d Sleef_cinz_cosd8_u10avx512fnofma(__m512d);
}

namespace {
// One call of each vector build: load, sin, cos, store. SLEEF's cinz
// builds give the scalar build's bits in every lane.
void sinCosSse2(const double* x, double* s, double* c)
{
    const __m128d v = _mm_loadu_pd(x);
    _mm_storeu_pd(s, Sleef_cinz_sind2_u10sse2(v));
    _mm_storeu_pd(c, Sleef_cinz_cosd2_u10sse2(v));
}
[[gnu::target("avx")]] void sinCosAvx(const double* x, double* s, double* c)
{
    const __m256d v = _mm256_loadu_pd(x);
    _mm256_storeu_pd(s, Sleef_cinz_sind4_u10avx(v));
    _mm256_storeu_pd(c, Sleef_cinz_cosd4_u10avx(v));
}
[[gnu::target("avx512f")]] void sinCosAvx512(const double* x, double* s, double* c)
{
    const __m512d v = _mm512_loadu_pd(x);
    _mm512_storeu_pd(s, Sleef_cinz_sind8_u10avx512fnofma(v));
    _mm512_storeu_pd(c, Sleef_cinz_cosd8_u10avx512fnofma(v));
}
} // namespace
#endif

void sinCos(const double* x, double* sines, double* cosines, std::size_t count)
{
    std::size_t i = 0;
#if defined(__x86_64__)
    const SimdPath path = simdPath();
    if (path == SimdPath::Avx512)
        for (; i + 8 <= count; i += 8) sinCosAvx512(x + i, sines + i, cosines + i);
    if (path == SimdPath::Avx512 || path == SimdPath::Avx)
        for (; i + 4 <= count; i += 4) sinCosAvx(x + i, sines + i, cosines + i);
    if (path != SimdPath::Scalar)
        for (; i + 2 <= count; i += 2) sinCosSse2(x + i, sines + i, cosines + i);
#endif
    for (; i < count; ++i) {
        sines[i] = sin(x[i]);
        cosines[i] = cos(x[i]);
    }
}

} // namespace softvdb::libm
