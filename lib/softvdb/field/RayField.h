#pragma once
/// @file RayField.h
/// @brief The field along one ray, t ↦ F(origin + t·direction), compiled for
/// the march: each key's gauge coordinates are affine in t (a GaugeLine), so
/// a point value costs a few multiply-adds and a segment bound is interval
/// arithmetic on lines (KeyEvaluator::segmentBound).

#include "softvdb/field/KeyEvaluator.h"

#include <cstdint>
#include <optional>

namespace softvdb {

/// One key seen from one ray; line.k0, line.k1 bound the t where its term can
/// be non-zero.
struct RayKey
{
    GaugeLine line;
    const KeyEvaluator* key;
};

/// The key as the ray sees it, or nothing when the ray misses its support.
inline std::optional<RayKey> rayKey(const KeyEvaluator& key, const Vec3d& origin, const Vec3d& direction)
{
    RayKey k{GaugeLine(), &key};
    if (!key.gaugeLine(origin, direction, k.line)) return std::nullopt;
    return k;
}

/// The sum of some keys' terms along a ray, in their order. Does not own the
/// keys, which it holds by pointer.
class RayField
{
public:
    RayField(const RayKey* const* keys, std::uint32_t count)
        : mKeys(keys)
        , mCount(count)
    {}

    /// F at parameter t.
    double value(double t) const
    {
        double sum = 0.0;
        for (std::uint32_t i = 0; i < mCount; ++i) sum += mKeys[i]->key->valueAlong(mKeys[i]->line, t);
        return sum;
    }

    /// Bounds on F and (WithSlope) on dF/dt over [a, b]. Summing the
    /// derivative ranges, not their magnitudes, lets keys whose slopes
    /// cancel in a blend give a tight bound.
    template <bool WithSlope = true> SegmentBound bound(double a, double b) const
    {
        SegmentBound sum;
        for (std::uint32_t i = 0; i < mCount; ++i) {
            const RayKey& k = *mKeys[i];
            const double lo = std::max(a, k.line.k0), hi = std::min(b, k.line.k1);
            if (lo > hi) continue; // outside the support on all of [a, b]: the term is 0
            SegmentBound one = k.key->segmentBound<WithSlope>(k.line, lo, hi);
            if (lo > a || hi < b) {
                // Part of [a, b] lies outside the support, where the term and its slope are 0.
                one.low = std::min(one.low, 0.0);
                one.high = std::max(one.high, 0.0);
                one.slopeLow = std::min(one.slopeLow, 0.0);
                one.slopeHigh = std::max(one.slopeHigh, 0.0);
            }
            sum.low += one.low;
            sum.high += one.high;
            sum.slopeLow += one.slopeLow;
            sum.slopeHigh += one.slopeHigh;
        }
        return sum;
    }

private:
    const RayKey* const* mKeys;
    std::uint32_t mCount;
};

/// F along a line with its sign turned, so that a march from inside (F > M)
/// looks for where -F rises to -M. Field: RayField or another with its
/// value and bound.
template <typename Field = RayField> struct NegatedField
{
    const Field& field;
    double value(double t) const { return -field.value(t); }
    template <bool WithSlope = true> SegmentBound bound(double a, double b) const
    {
        const SegmentBound s = field.template bound<WithSlope>(a, b);
        SegmentBound n;
        n.low = -s.high;
        n.high = -s.low;
        n.slopeLow = -s.slopeHigh;
        n.slopeHigh = -s.slopeLow;
        return n;
    }
};
template <typename Field> NegatedField(const Field&) -> NegatedField<Field>;

} // namespace softvdb
