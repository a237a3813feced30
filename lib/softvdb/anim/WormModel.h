#pragma once
/// @file WormModel.h
/// @brief The crawling larva of the seed thesis (docs/model.md §7): the
/// kinematics of a rig, whose compression wave runs from tail to head, and
/// the keys of each pose resting on the ground.
///
/// Segment i (1 = tail … N = head) has rest half-extents (a_i, b_i, c_i) and
/// rest length ℓ_i = 2·spacing·c_i along the crawl direction. A step of
/// length P ≤ MP = maxStepFraction · Σℓ gives every segment a maximum
/// compression m_i = P·ℓ_i / Σ_tail ℓ_j; with S_i = Σ_{j≤i} m_j and X = S_N,
/// segment i carries the overlap of [S_{i-1}, S_i] with the packet:
///   phase 1, 0 ≤ t ≤ T:        [0, e(t)],  e = P/2 (1 - cos(π t / T)),   head end still
///   phases 2–3, 0 ≤ t ≤ PT:    [w, w + P] ∩ [0, X],  w = X/2 (1 - cos(π t / PT)),  tail end still
/// A segment compressed by κ has length ℓ - κ; its main key's c scales by
/// (ℓ - κ)/ℓ and a, b by √(ℓ/(ℓ - κ)), so a·b·c is constant exactly.

#include "softvdb/anim/WormRig.h"
#include "softvdb/field/Key.h"

#include <vector>

namespace softvdb {

/// One segment at one moment.
struct SegmentPose
{
    double compression = 0.0; ///< κ_i, world units
    double length = 0.0;      ///< ℓ_i - κ_i
    double start = 0.0;       ///< distance of its rear end from the rig's start, along the direction
    Vec3d axes;               ///< main key's (a, b, c)
};

struct WormPose
{
    double time = 0.0;    ///< seconds since the crawl began
    int step = 0;         ///< 0-based
    int phase = 1;        ///< 1 (tail contraction) or 2 (wave and head extension)
    double tailEnd = 0.0; ///< along the direction, from the start
    double headEnd = 0.0;
    std::vector<SegmentPose> segments;
};

class WormModel
{
public:
    /// Validates the rig (checkRig); throws InputError naming the rig and the
    /// field (e.g. a step longer than the maximum).
    explicit WormModel(WormRig rig);

    const WormRig& rig() const { return mRig; }
    std::size_t segmentCount() const { return mRestLength.size(); }
    double restLength(std::size_t i) const { return mRestLength[i]; }
    double restBodyLength() const { return mRestBody; }
    double maxCompression(std::size_t i) const { return mMaxCompression[i]; }
    double maxStep() const { return mRig.maxStepFraction * mRestBody; }
    double contractionTime() const { return mRig.stepTime * mRig.contractionFraction; } ///< T
    double waveTime() const { return mRig.stepTime - contractionTime(); }               ///< PT
    /// e(t) of phase 1.
    double contraction(double t) const;

    WormPose poseAt(double seconds) const;

    /// The largest compression any segment reaches, as a fraction of its rest length.
    double largestCompressionRatio() const;

    /// The directions of the crawl, up (world y) and to the body's right.
    const Vec3d& direction() const { return mDirection; }
    const Vec3d& up() const { return mUp; }
    const Vec3d& side() const { return mSide; }

    /// The keys of a pose: per segment a cylinder (n = 2) and its ring, each
    /// segment lowered or raised until its lowest surface point, found from
    /// the field at the rig's Magic, lies on y = 0.
    std::vector<Key> keysOf(const WormPose& pose) const;

private:
    /// Keys of segment `index` (0 at the tail), with the ids seg<i> and
    /// seg<i>.ring<k> (i from 1), the same in every frame.
    std::vector<Key> segmentKeys(const SegmentPose& segment, std::size_t index, double height) const;
    /// Every segment's keys, segment i raised to heights[i].
    std::vector<Key> poseKeys(const WormPose& pose, const std::vector<double>& heights) const;
    /// Height of the lowest point where the vertical line below `top` enters F ≥ M.
    double lowestCrossing(const class FieldSampler& field, const Vec3d& top, double radius) const;

    WormRig mRig;
    Vec3d mDirection, mUp, mSide;
    std::vector<double> mRestLength, mMaxCompression, mCompressionStart; // ℓ_i, m_i, S_{i-1}
    double mRestBody = 0.0, mTotalCompression = 0.0;                     // Σℓ, X
};

} // namespace softvdb
