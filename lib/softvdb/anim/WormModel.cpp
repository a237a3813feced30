#include "softvdb/anim/WormModel.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Libm.h"
#include "softvdb/field/FieldSampler.h"

#include <algorithm>
#include <cmath>

namespace softvdb {

namespace {

/// Length of the overlap of [a0, a1] and [b0, b1].
double overlap(double a0, double a1, double b0, double b1)
{
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Vertical lines per segment on which its lowest point is sought.
constexpr int kGroundLines = 9;

} // namespace

WormModel::WormModel(WormRig rig)
    : mRig(std::move(rig))
{
    const WormRig& r = mRig;
    try {
        checkRig(r);
    } catch (const RigError& e) {
        throw InputError(r.source + ": " + e.field() + ": " + e.what());
    }
    mDirection = Vec3d(r.direction[0], 0.0, r.direction[2]).unit();
    mUp = Vec3d(0.0, 1.0, 0.0);
    mSide = mDirection.cross(mUp); // u_b of each key: u_a (up) × u_b = u_c (direction)
    mRestBody = restBodyLengthOf(r);
    double tail = 0.0;
    for (int i = 0; i < r.tailSegments; ++i) tail += 2.0 * r.spacing * r.segments[i][2];
    double s = 0.0;
    for (const Vec3d& segment : r.segments) {
        const double length = 2.0 * r.spacing * segment[2];
        mRestLength.push_back(length);
        mCompressionStart.push_back(s);
        mMaxCompression.push_back(r.stepLength * length / tail);
        s += mMaxCompression.back();
    }
    mTotalCompression = s;
}

double WormModel::largestCompressionRatio() const
{
    double ratio = 0.0;
    for (std::size_t i = 0; i < segmentCount(); ++i) ratio = std::max(ratio, mMaxCompression[i] / mRestLength[i]);
    return ratio;
}

double WormModel::contraction(double t) const
{
    return 0.5 * mRig.stepLength * (1.0 - libm::cos(M_PI * std::clamp(t / contractionTime(), 0.0, 1.0)));
}

WormPose WormModel::poseAt(double seconds) const
{
    const WormRig& r = mRig;
    WormPose pose;
    pose.time = std::clamp(seconds, 0.0, r.steps * r.stepTime);
    pose.step = std::min(r.steps - 1, int(std::floor(pose.time / r.stepTime)));
    const double tau = pose.time - pose.step * r.stepTime;
    const double base = pose.step * r.stepLength;

    // The compression packet, in the compression coordinate [0, X].
    double packet0, packet1;
    if (tau <= contractionTime()) {
        pose.phase = 1;
        packet0 = 0.0;
        packet1 = contraction(tau);
    } else {
        pose.phase = 2;
        const double u = std::clamp((tau - contractionTime()) / waveTime(), 0.0, 1.0);
        packet0 = 0.5 * mTotalCompression * (1.0 - libm::cos(M_PI * u));
        packet1 = std::min(packet0 + r.stepLength, mTotalCompression);
    }

    double bodyLength = 0.0;
    pose.segments.resize(segmentCount());
    for (std::size_t i = 0; i < segmentCount(); ++i) {
        SegmentPose& s = pose.segments[i];
        s.compression = overlap(mCompressionStart[i], mCompressionStart[i] + mMaxCompression[i], packet0, packet1);
        s.length = mRestLength[i] - s.compression;
        const double cScale = s.length / mRestLength[i];
        const double abScale = std::sqrt(1.0 / cScale);
        s.axes = Vec3d(r.segments[i][0] * abScale, r.segments[i][1] * abScale, r.segments[i][2] * cScale);
        bodyLength += s.length;
    }
    // Phase 1 anchors the head end, phases 2–3 the tail end.
    if (pose.phase == 1) {
        pose.headEnd = base + mRestBody;
        pose.tailEnd = pose.headEnd - bodyLength;
    } else {
        pose.tailEnd = base + r.stepLength;
        pose.headEnd = pose.tailEnd + bodyLength;
    }
    double at = pose.tailEnd;
    for (SegmentPose& s : pose.segments) {
        s.start = at;
        at += s.length;
    }
    return pose;
}

std::vector<Key> WormModel::segmentKeys(const SegmentPose& segment, std::size_t index, double height) const
{
    const WormRig& r = mRig;
    const Vec3d start(r.start[0], 0.0, r.start[2]);
    Mat3d frame;
    frame.setColumns(mUp, mSide, mDirection);
    Key main;
    main.shape = Shape::Cylinder;
    main.n = 2.0;
    main.kernel = Kernel(r.kernel);
    main.center = start + mDirection * (segment.start + 0.5 * segment.length) + mUp * height;
    main.worldFromLocal = frame;
    main.axes = segment.axes;
    main.color = r.color;
    main.id = "seg" + std::to_string(index + 1);
    std::vector<Key> keys{main};
    // The tyre ring: sub-keys around the middle, the first straight down.
    for (int k = 0; k < r.ringKeys; ++k) {
        const double angle = 2.0 * M_PI * k / r.ringKeys;
        const Vec3d offset = (-mUp * libm::cos(angle) + mSide * libm::sin(angle)) * (r.ringRadius * segment.axes[0]);
        Key ring = main;
        ring.shape = Shape::Superellipsoid;
        ring.n = r.ringExponent;
        ring.center = main.center + offset;
        ring.axes = Vec3d(r.ringSize * segment.axes[0], r.ringSize * segment.axes[0], segment.axes[2]);
        ring.weight = r.ringWeight;
        ring.color = r.color * 0.85;
        ring.id = main.id + ".ring" + std::to_string(k + 1);
        keys.push_back(ring);
    }
    return keys;
}

double WormModel::lowestCrossing(const FieldSampler& field, const Vec3d& top, double radius) const
{
    // Up from below (outside) to the first point inside: the lowest crossing,
    // under any waist between the main key and the bottom ring key.
    const double step = 0.05 * radius;
    if (field.value(top) < mRig.magic) return top[1]; // not inside here: no bottom to find on this line
    // Start from outside: the body is never more than a few radii tall, so a
    // field still inside 2¹⁷ radii down is not a body on a ground.
    double reach = 2.0 * radius;
    for (int doubling = 0; field.value(top - mUp * reach) >= mRig.magic; ++doubling) {
        if (doubling == 16 || !std::isfinite(reach)) {
            throw InputError(mRig.source
                             + ": the larva's ground contact cannot be found: the field stays above magic "
                               "far below a segment");
        }
        reach *= 2.0;
    }
    double outside = reach, inside = reach - step;
    while (inside > 0.0 && field.value(top - mUp * inside) < mRig.magic) {
        outside = inside;
        inside -= step;
    }
    inside = std::max(inside, 0.0);
    for (int b = 0; b < 60; ++b) {
        const double mid = 0.5 * (inside + outside);
        (field.value(top - mUp * mid) >= mRig.magic ? inside : outside) = mid;
    }
    return top[1] - 0.5 * (inside + outside);
}

std::vector<Key> WormModel::poseKeys(const WormPose& pose, const std::vector<double>& heights) const
{
    std::vector<Key> keys;
    keys.reserve(segmentCount() * (1 + std::size_t(std::max(0, mRig.ringKeys))));
    for (std::size_t i = 0; i < segmentCount(); ++i) {
        const std::vector<Key> segment = segmentKeys(pose.segments[i], i, heights[i]);
        keys.insert(keys.end(), segment.begin(), segment.end());
    }
    return keys;
}

std::vector<Key> WormModel::keysOf(const WormPose& pose) const
{
    const std::size_t n = segmentCount();
    const std::size_t perSegment = 1 + std::size_t(std::max(0, mRig.ringKeys));
    // Start with each main key's own bottom on the ground, then let the field
    // decide: find each segment's lowest surface point below its centre and
    // move the segment by it, until every one rests on y = 0 (neighbours'
    // blending shifts them a little, so a few rounds).
    std::vector<double> heights(n);
    const double gStar = std::sqrt(Kernel(mRig.kernel).inverse(mRig.magic));
    for (std::size_t i = 0; i < n; ++i) heights[i] = gStar * pose.segments[i].axes[0];
    std::vector<Key> keys = poseKeys(pose, heights);
    const double tolerance = 1e-7 * mRestBody;
    for (int round = 0; round < 20; ++round) {
        const FieldSampler field(keys);
        double worst = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            // The lowest crossing over vertical lines across the segment's own
            // stretch of the body: where it blends with a bigger neighbour the
            // bottom can sag below its centre line.
            const SegmentPose& segment = pose.segments[i];
            const Vec3d centre = keys[i * perSegment].center;
            double lowest = INFINITY;
            for (int line = 0; line < kGroundLines; ++line) {
                const double along = segment.length * ((line + 0.5) / kGroundLines - 0.5);
                lowest = std::min(lowest, lowestCrossing(field, centre + mDirection * along, segment.axes[0]));
            }
            heights[i] -= lowest;
            worst = std::max(worst, std::abs(lowest));
        }
        keys = poseKeys(pose, heights);
        if (worst < tolerance) break;
    }
    return keys;
}

} // namespace softvdb
