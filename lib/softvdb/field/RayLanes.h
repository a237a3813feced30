#pragma once
/// @file RayLanes.h
/// @brief RayField's value and segment bound over round keys of one kernel,
/// key after key in vector lanes: the march of the level set's band voxels
/// (grid/LevelSet.cpp), where a particle's voxel meets dozens of keys.
/// Each lane does KeyEvaluator::valueAlong's or segmentBound's operations
/// in their order, and the terms are then summed one after another in the
/// keys' order, so value and bound have RayField's bits on every path of
/// core/Simd.h (core/Lanes.h says why).

#include "softvdb/core/Simd.h"
#include "softvdb/field/RayField.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace softvdb {

class RoundRayField;

/// Keys a line must meet for a march to take the lanes: with fewer, filling
/// the arrays costs about what the lanes save (the bits are the same).
inline constexpr std::uint32_t kRayLaneKeys = 4;

/// The lanes of one kernel on one path (roundRayLanes).
struct RoundRayLanes
{
    double (*value)(const RoundRayField& field, double t);
    SegmentBound (*bound)(const RoundRayField& field, double a, double b);
    SegmentBound (*boundWithoutSlope)(const RoundRayField& field, double a, double b);
};

/// The lanes for keys of this kernel on `path`, or nullptr where they do
/// not run: the scalar path, or a kernel without lanes.
const RoundRayLanes* roundRayLanes(KernelType kernel, SimdPath path);

/// Whether a key is round for the lanes: a sphere or a superellipsoid of
/// n = 2, whose gauge line has a vertex form and no slab (a RoundRayField's
/// keys, and NearTerms.h's).
bool roundRayKey(const KeyEvaluator& key);

/// The lanes that `count` keys (indices into `evaluators`) share on `path`:
/// each a roundRayKey, all of one kernel with the same constants; nullptr
/// otherwise, or for no keys.
const RoundRayLanes* sharedRoundRayLanes(const std::vector<KeyEvaluator>& evaluators, const std::uint32_t* keys,
                                         std::size_t count, SimdPath path);

/// The keys of one line as arrays, for the lanes of their one kernel:
/// value(t) and bound(a, b) are RayField's over the same keys in the same
/// order, to the bit. Holds its arrays, so that one field serves many lines.
class RoundRayField
{
public:
    /// The lines of `count` keys for `lanes`, each a roundRayKey of their
    /// kernel, all with the same constants (sharedRoundRayLanes).
    void assign(const RoundRayLanes& lanes, const RayKey* const* keys, std::uint32_t count);

    double value(double t) const { return mLanes->value(*this, t); }
    template <bool WithSlope = true> SegmentBound bound(double a, double b) const
    {
        return WithSlope ? mLanes->bound(*this, a, b) : mLanes->boundWithoutSlope(*this, a, b);
    }

    /// The arrays, each `padded()` long: the keys' lines and signed
    /// weights, then room for each key's terms.
    enum Array { Kv, Qv, A, K0, K1, Weight, Magnitude, Low, High, SlopeLow, SlopeHigh, kArrays };
    double* array(Array which) const { return mData.data() + std::size_t(which) * mPadded; }
    std::uint32_t count() const { return mCount; }
    std::uint32_t padded() const { return mPadded; }
    const KernelConstants& constants() const { return mConstants; }

private:
    const RoundRayLanes* mLanes = nullptr;
    KernelConstants mConstants;
    std::uint32_t mCount = 0, mPadded = 0;
    mutable std::vector<double> mData;
};

} // namespace softvdb
