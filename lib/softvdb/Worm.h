#pragma once
/// @file Worm.h
/// @brief The crawling larva of the seed thesis (SPEC §4): a rig of
/// segments whose compression wave runs from tail to head, as an animated scene.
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

#include "softvdb/Scene.h"

#include <string>
#include <vector>

namespace softvdb {

/// The rig: what `softvdb worm` reads. Defaults are the seed example.
struct WormRig
{
    std::string source = "(seed example)";
    std::vector<Vec3d> segments = seedSegments();  ///< (a, b, c) per segment, tail to head
    Vec3d direction{1.0, 0.0, 0.0};     ///< crawl direction, in the ground plane y = 0
    Vec3d start{0.0};                   ///< where the tail end rests at t = 0 (y ignored)
    double stepLength = 16.0;           ///< P, world units
    double stepTime = 1.0;              ///< seconds per step (T + PT)
    int steps = 1;
    double frameRate = 24.0;            ///< frames per second
    /// Group sizes, tail to head; they sum to the segment count. The model
    /// depends on the tail alone (m_i = P·ℓ_i / Σ_tail ℓ); middle and head
    /// only name the rest, as the thesis does.
    int tailSegments = 8;
    int middleSegments = 3;
    int headSegments = 2;
    double contractionFraction = 0.3;   ///< T / stepTime: phase 1's share of a step
    double spacing = 0.62;              ///< centre distance / (c_i + c_{i+1})
    double maxStepFraction = 0.25;      ///< MP / rest body length
    int ringKeys = 8;                   ///< sub-keys in each segment's tyre ring (0: none)
    double ringRadius = 0.5;            ///< ring centres' distance from the axis, in units of the main key's a
    double ringSize = 0.45;             ///< ring keys' a = b, in units of the main key's a
    double ringWeight = 0.35;
    double ringExponent = 2.5;          ///< the ring keys' superellipsoid n
    double magic = 0.5;
    KernelType kernel = KernelType::Quartic;
    double voxelSize = 0.5;             ///< written into the scene
    Vec3d color{0.82, 0.62, 0.42};

    /// The seed's table (SPEC §4).
    static std::vector<Vec3d> seedSegments();
};

/// Reads a rig file (YAML; every field optional, see the README). Throws ParseError.
WormRig readWormRig(const std::string& path);
WormRig parseWormRig(const std::string& text, const std::string& sourceName);

/// One segment at one moment.
struct SegmentPose
{
    double compression = 0.0;  ///< κ_i, world units
    double length = 0.0;       ///< ℓ_i - κ_i
    double start = 0.0;        ///< distance of its rear end from the rig's start, along the direction
    Vec3d axes;                ///< main key's (a, b, c)
};

struct WormPose
{
    double time = 0.0;        ///< seconds since the crawl began
    int step = 0;             ///< 0-based
    int phase = 1;            ///< 1 (tail contraction) or 2 (wave and head extension)
    double tailEnd = 0.0;     ///< along the direction, from the start
    double headEnd = 0.0;
    std::vector<SegmentPose> segments;
};

class WormModel
{
public:
    /// Validates the rig; throws InputError (e.g. a step longer than the maximum).
    explicit WormModel(WormRig rig);

    const WormRig& rig() const { return mRig; }
    std::size_t segmentCount() const { return mRestLength.size(); }
    double restLength(std::size_t i) const { return mRestLength[i]; }
    double restBodyLength() const { return mRestBody; }
    double maxCompression(std::size_t i) const { return mMaxCompression[i]; }
    double maxStep() const { return mRig.maxStepFraction * mRestBody; }
    double contractionTime() const { return mRig.stepTime * mRig.contractionFraction; }  ///< T
    double waveTime() const { return mRig.stepTime - contractionTime(); }                ///< PT
    /// e(t) of phase 1.
    double contraction(double t) const;

    WormPose poseAt(double seconds) const;

    /// The keys of a pose: per segment a cylinder (n = 2) and its ring, each
    /// segment lowered or raised until its lowest surface point, found from
    /// the field, lies on y = 0.
    std::vector<Key> keysOf(const WormPose& pose) const;

    /// The animated scene: frames 1 … round(steps·stepTime·rate) + 1 at t = (frame - 1)/rate,
    /// with a camera that sees the whole crawl, a ground plane and lights.
    Scene crawlScene() const;

private:
    std::vector<Key> segmentKeys(const SegmentPose& segment, double height) const;
    /// Height of the lowest point where the vertical line below `top` enters F ≥ M.
    double lowestCrossing(const class FieldSampler& field, const Vec3d& top, double radius) const;

    WormRig mRig;
    Vec3d mDirection, mUp, mSide;
    std::vector<double> mRestLength, mMaxCompression, mCompressionStart;  // ℓ_i, m_i, S_{i-1}
    double mRestBody = 0.0, mTotalCompression = 0.0;                     // Σℓ, X
};

} // namespace softvdb
