#include "softvdb/field/Powers.h"

#include "softvdb/core/Simd.h"
#include "softvdb/field/ShapeLanes.h"
#include "softvdb/field/ShapeUnit.h"

namespace softvdb {

namespace {

#if defined(__x86_64__)

template <typename D> SOFTVDB_LANE_INLINE void powersOf(const double* base, int count, double p, double* out)
{
    // Whole vectors over a padded copy: the lanes past count take 1/2, a
    // base on pow's main path.
    alignas(64) double in[8] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, result[8];
    for (int i = 0; i < count; ++i) in[i] = base[i];
    for (int i = 0; i < count; i += D::kWidth) lanes::powerLanes(D::load(in + i), p).store(result + i);
    for (int i = 0; i < count; ++i) out[i] = result[i];
}

void powersSse2(const double* base, int count, double p, double* out) { powersOf<lanes::D2>(base, count, p, out); }
SOFTVDB_AVX_FUNCTION void powersAvx(const double* base, int count, double p, double* out)
{
    // Two or fewer bases: one SSE2 vector beats a half-empty AVX one.
    if (count <= 2) return powersOf<lanes::D2>(base, count, p, out);
    powersOf<lanes::D4>(base, count, p, out);
}
SOFTVDB_AVX512_FUNCTION void powersAvx512(const double* base, int count, double p, double* out)
{
    if (count <= 2) return powersOf<lanes::D2>(base, count, p, out);
    if (count <= 4) return powersOf<lanes::D4>(base, count, p, out);
    powersOf<lanes::D8>(base, count, p, out);
}

#endif

} // namespace

void powers(const double* base, int count, double p, double* out)
{
#if defined(__x86_64__)
    switch (simdPath()) {
    case SimdPath::Avx512: return powersAvx512(base, count, p, out);
    case SimdPath::Avx: return powersAvx(base, count, p, out);
    case SimdPath::Sse2: return powersSse2(base, count, p, out);
    case SimdPath::Scalar: break;
    }
#endif
    for (int i = 0; i < count; ++i) out[i] = power(base[i], p);
}

} // namespace softvdb
