#include "softvdb/field/RayLanes.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/KernelLanes.h"

#include <array>
#include <cstring>
#include <type_traits>
#include <utility>

namespace softvdb {

namespace {

/// Where a line's padding lanes put their key: out of every segment (k0 > k1)
/// and of the support (q ≥ 1), with no weight, so that each term is 0.
constexpr double kPad[RoundRayField::kArrays] = {0.0, 2.0, 0.0, INFINITY, -INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};

#if defined(__x86_64__)

// std::min(a, b) and std::max(a, b), which return a where neither is less.
template <typename D> SOFTVDB_LANE_INLINE D lesser(D a, D b) { return select(b < a, b, a); }
template <typename D> SOFTVDB_LANE_INLINE D greater(D a, D b) { return select(a < b, b, a); }

/// RayField::value: Σ valueAlong(line, t) in the keys' order, where a round
/// key's term is s·w·K(q) for q = qv + a·(t − kv)² < 1, else 0.
template <typename D, typename Unit> inline double value(const RoundRayField& field, double t)
{
    const KernelConstants& constants = field.constants();
    const double *kv = field.array(RoundRayField::Kv), *qv = field.array(RoundRayField::Qv);
    const double *a = field.array(RoundRayField::A), *w = field.array(RoundRayField::Weight);
    double* terms = field.array(RoundRayField::Low);
    const std::uint32_t count = field.count();
    for (std::uint32_t i = 0; i < count; i += D::kWidth) {
        const D d = D(t) - D::load(kv + i);
        const D q = D::load(qv + i) + D::load(a + i) * d * d;
        select(q < 1.0, D::load(w + i) * Unit::valueLanes(constants, q), D(0.0)).store(terms + i);
    }
    double sum = 0.0;
    for (std::uint32_t i = 0; i < count; ++i) sum += terms[i];
    return sum;
}

/// RayField::bound: each key's KeyEvaluator::segmentBound (its round case)
/// on [a, b] clipped to its support, widened to 0 where the clip cuts the
/// segment, summed in the keys' order. A key whose support misses [a, b]
/// adds +0 to each sum, which leaves sums that start at +0 as they are.
template <typename D, typename Unit, bool kWithSlope>
inline SegmentBound bound(const RoundRayField& field, double segmentA, double segmentB)
{
    const KernelConstants& constants = field.constants();
    const double *kvs = field.array(RoundRayField::Kv), *qvs = field.array(RoundRayField::Qv);
    const double *as = field.array(RoundRayField::A), *k0s = field.array(RoundRayField::K0);
    const double *k1s = field.array(RoundRayField::K1), *ws = field.array(RoundRayField::Weight);
    const double* magnitudes = field.array(RoundRayField::Magnitude);
    double *lows = field.array(RoundRayField::Low), *highs = field.array(RoundRayField::High);
    double *slopeLows = field.array(RoundRayField::SlopeLow), *slopeHighs = field.array(RoundRayField::SlopeHigh);
    const std::uint32_t count = field.count();
    const D a(segmentA), b(segmentB), zero(0.0);
    for (std::uint32_t i = 0; i < count; i += D::kWidth) {
        const D kv = D::load(kvs + i), qv = D::load(qvs + i), slope = D::load(as + i);
        const D k0 = D::load(k0s + i), k1 = D::load(k1s + i);
        const D lo = greater(a, k0), hi = lesser(b, k1);
        const auto missed = hi < lo;
        const D dLo = lo - kv, dHi = hi - kv;
        const D qa = qv + slope * dLo * dLo, qb = qv + slope * dHi * dHi;
        const D qMin = select((lo < kv) & (kv < hi), qv, lesser(qa, qb));
        const D qMax = greater(qa, qb);
        const auto beyond = qMax >= 1.0;
        const D fHigh = Unit::valueLanes(constants, qMin);
        const D fLow = select(beyond, zero, Unit::valueLanes(constants, qMax));
        const D w = D::load(ws + i), weight = D::load(magnitudes + i);
        const auto positive = zero < w;
        const D negative = weight * -1.0;
        const D upper = fHigh + 1e-12, lower = greater(zero, fLow - 1e-12);
        D high = select(positive, weight * upper, negative * lower);
        D low = select(positive, weight * lower, negative * upper);
        // Nothing where the support misses the segment or q ≥ 1 all along
        // it; 0 is in the range where the clip cuts the segment short.
        const auto none = missed | (qMin >= 1.0);
        const auto clipped = (a < lo) | (hi < b);
        low = select(none, zero, low);
        high = select(none, zero, high);
        select(clipped, select(zero < low, zero, low), low).store(lows + i);
        select(clipped, select(high < zero, zero, high), high).store(highs + i);
        if constexpr (kWithSlope) {
            const D dqLow = (2.0 * slope) * (lo - kv), dqHigh = (2.0 * slope) * (hi - kv);
            const D kLow = Unit::derivativeInsideLanes(constants, qMin);
            const D kHigh = select(beyond, zero, Unit::derivativeInsideLanes(constants, qMax));
            // productRange: the least and the greatest of the four products, first kept on ties.
            const D p0 = kLow * dqLow, p1 = kLow * dqHigh, p2 = kHigh * dqLow, p3 = kHigh * dqHigh;
            D dLow = lesser(lesser(lesser(p0, p1), p2), p3);
            D dHigh = greater(greater(greater(p0, p1), p2), p3);
            const D slack = 1e-12 * greater(abs(dLow), abs(dHigh));
            dLow = dLow - slack;
            dHigh = dHigh + slack;
            D slopeLow = select(none, zero, select(positive, weight * dLow, negative * dHigh));
            D slopeHigh = select(none, zero, select(positive, weight * dHigh, negative * dLow));
            select(clipped, select(zero < slopeLow, zero, slopeLow), slopeLow).store(slopeLows + i);
            select(clipped, select(slopeHigh < zero, zero, slopeHigh), slopeHigh).store(slopeHighs + i);
        }
    }
    SegmentBound sum;
    for (std::uint32_t i = 0; i < count; ++i) {
        sum.low += lows[i];
        sum.high += highs[i];
        if constexpr (kWithSlope) {
            sum.slopeLow += slopeLows[i];
            sum.slopeHigh += slopeHighs[i];
        }
    }
    return sum;
}

// Each width's functions, with the target attribute its lanes need.
template <typename Unit> double valueSse2(const RoundRayField& f, double t) { return value<lanes::D2, Unit>(f, t); }
template <typename Unit> SOFTVDB_AVX_FUNCTION double valueAvx(const RoundRayField& f, double t)
{
    return value<lanes::D4, Unit>(f, t);
}
template <typename Unit> SOFTVDB_AVX512_FUNCTION double valueAvx512(const RoundRayField& f, double t)
{
    return value<lanes::D8, Unit>(f, t);
}
template <typename Unit, bool kSlope> SegmentBound boundSse2(const RoundRayField& f, double a, double b)
{
    return bound<lanes::D2, Unit, kSlope>(f, a, b);
}
template <typename Unit, bool kSlope>
SOFTVDB_AVX_FUNCTION SegmentBound boundAvx(const RoundRayField& f, double a, double b)
{
    return bound<lanes::D4, Unit, kSlope>(f, a, b);
}
template <typename Unit, bool kSlope>
SOFTVDB_AVX512_FUNCTION SegmentBound boundAvx512(const RoundRayField& f, double a, double b)
{
    return bound<lanes::D8, Unit, kSlope>(f, a, b);
}

template <typename Unit> constexpr RoundRayLanes kSse2{valueSse2<Unit>, boundSse2<Unit, true>, boundSse2<Unit, false>};
template <typename Unit> constexpr RoundRayLanes kAvx{valueAvx<Unit>, boundAvx<Unit, true>, boundAvx<Unit, false>};
template <typename Unit>
constexpr RoundRayLanes kAvx512{valueAvx512<Unit>, boundAvx512<Unit, true>, boundAvx512<Unit, false>};

#endif

} // namespace

const RoundRayLanes* roundRayLanes(KernelType kernel, SimdPath path)
{
#if defined(__x86_64__)
    return withKernel(kernel, [path](auto unit) -> const RoundRayLanes* {
        using Unit = decltype(unit);
        if constexpr (KernelHasLanes<Unit>::value) {
            switch (path) {
            case SimdPath::Avx512: return &kAvx512<Unit>;
            case SimdPath::Avx: return &kAvx<Unit>;
            case SimdPath::Sse2: return &kSse2<Unit>;
            case SimdPath::Scalar: break;
            }
        }
        return nullptr;
    });
#else
    (void)kernel;
    (void)path;
    return nullptr;
#endif
}

bool roundRayKey(const KeyEvaluator& key)
{
    const Falloff& falloff = key.falloff();
    return falloff.shape == Shape::Sphere || (falloff.shape == Shape::Superellipsoid && falloff.n == 2.0);
}

const RoundRayLanes* sharedRoundRayLanes(const std::vector<KeyEvaluator>& evaluators, const std::uint32_t* keys,
                                         std::size_t count, SimdPath path)
{
    if (count == 0) return nullptr;
    const Kernel& first = evaluators[keys[0]].falloff().kernel;
    for (std::size_t i = 0; i < count; ++i) {
        const KeyEvaluator& key = evaluators[keys[i]];
        const Kernel& kernel = key.falloff().kernel;
        if (!roundRayKey(key) || kernel.type() != first.type()
            || std::memcmp(&kernel.constants(), &first.constants(), sizeof(KernelConstants)) != 0)
            return nullptr;
    }
    return roundRayLanes(first.type(), path);
}

void RoundRayField::assign(const RoundRayLanes& lanes, const RayKey* const* keys, std::uint32_t count)
{
    mLanes = &lanes;
    mCount = count;
    mPadded = (count + 7u) & ~7u;
    if (mData.size() < std::size_t(kArrays) * mPadded) mData.resize(std::size_t(kArrays) * mPadded);
    if (count > 0) mConstants = keys[0]->key->falloff().kernel.constants();
    double *kv = array(Kv), *qv = array(Qv), *a = array(A), *k0 = array(K0), *k1 = array(K1);
    double *w = array(Weight), *magnitude = array(Magnitude);
    for (std::uint32_t i = 0; i < count; ++i) {
        const GaugeLine& line = keys[i]->line;
        kv[i] = line.kv;
        qv[i] = line.qv;
        a[i] = line.a;
        k0[i] = line.k0;
        k1[i] = line.k1;
        w[i] = keys[i]->key->signedWeight();
        magnitude[i] = std::abs(w[i]);
    }
    for (int which = 0; which < kArrays; ++which) {
        double* values = array(Array(which));
        for (std::uint32_t i = count; i < mPadded; ++i) values[i] = kPad[which];
    }
}

} // namespace softvdb
