#include "softvdb/Worm.h"

#include "softvdb/Error.h"
#include "softvdb/FieldSampler.h"
#include "softvdb/YamlReader.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace softvdb {

namespace {

double bodyLengthOf(const std::vector<Vec3d>& segments, double spacing)
{
    double sum = 0.0;
    for (const Vec3d& s : segments) sum += 2.0 * spacing * s[2];
    return sum;
}

/// Length of the overlap of [a0, a1] and [b0, b1].
double overlap(double a0, double a1, double b0, double b1)
{
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Vertical lines per segment on which its lowest point is sought.
constexpr int kGroundLines = 9;

std::string maxStepMessage(const WormRig& rig, double body)
{
    return fmt::format("step length {:g} exceeds the maximum step {:.4g} (max_step_fraction {:g} of the rest "
                       "body length {:.4g})",
                       rig.stepLength, rig.maxStepFraction * body, rig.maxStepFraction, body);
}

} // namespace

std::vector<Vec3d> WormRig::seedSegments()
{
    return {{12.05, 12.05, 3.05}, {12.25, 12.25, 3.35}, {12.9, 12.9, 3.6}, {13.6, 13.6, 4.0},
            {14.6, 14.6, 4.6},    {14.6, 14.6, 5.5},    {15.7, 15.7, 6.0}, {16.6, 16.6, 6.8},
            {18.2, 18.2, 8.2},    {18.8, 18.8, 8.8},    {17.5, 17.5, 7.5}, {14.0, 14.0, 4.8},
            {6.0, 6.0, 6.0}};
}

WormRig parseWormRig(const std::string& text, const std::string& sourceName)
{
    const YAML::Node root = loadYaml(text, sourceName);
    const YamlReader r(sourceName);
    WormRig rig;
    rig.source = sourceName;
    if (!root || root.IsNull()) return rig;  // an empty rig is the seed example
    r.checkFields(root, "", {"description", "segments", "direction", "start", "step_length", "step_time", "steps",
                             "frame_rate", "groups", "contraction_fraction", "spacing", "max_step_fraction", "ring",
                             "magic", "kernel", "voxel_size", "color"});
    if (const YAML::Node d = root["description"]) r.string(d, "description");
    if (const YAML::Node list = root["segments"]) {
        if (!list.IsSequence() || list.size() < 2) r.fail(list, "segments", "expected a list of at least 2 [a, b, c] rows");
        rig.segments.clear();
        for (std::size_t i = 0; i < list.size(); ++i) {
            rig.segments.push_back(r.positiveVec3(list[i], "segments[" + std::to_string(i) + "]"));
        }
    }
    if (const YAML::Node d = root["direction"]) {
        rig.direction = r.direction(d, "direction");
        if (std::abs(rig.direction[1]) > 1e-9 * rig.direction.length() || std::hypot(rig.direction[0], rig.direction[2]) == 0.0) {
            r.fail(d, "direction", "must lie in the ground plane (y = 0)");
        }
    }
    if (const YAML::Node s = root["start"]) rig.start = r.vec3(s, "start");
    if (const YAML::Node p = root["step_length"]) rig.stepLength = r.positive(p, "step_length");
    if (const YAML::Node t = root["step_time"]) rig.stepTime = r.positive(t, "step_time");
    if (const YAML::Node s = root["steps"]) rig.steps = r.integer(s, "steps", 1);
    if (const YAML::Node f = root["frame_rate"]) rig.frameRate = r.positive(f, "frame_rate");
    const int segments = int(rig.segments.size());
    if (const YAML::Node g = root["groups"]) {
        r.checkFields(g, "groups", {"tail", "middle", "head"});
        rig.tailSegments = r.integer(r.required(g, "groups", "tail"), "groups.tail", 1);
        rig.middleSegments = r.integer(r.required(g, "groups", "middle"), "groups.middle", 0);
        rig.headSegments = r.integer(r.required(g, "groups", "head"), "groups.head", 1);
        if (rig.tailSegments + rig.middleSegments + rig.headSegments != segments) {
            r.fail(g, "groups", fmt::format("tail + middle + head must be the segment count, {}", segments));
        }
    } else if (root["segments"]) {
        // Scale the seed's 8 / 3 / 2 split to the segment count.
        rig.tailSegments = std::max(1, int(std::lround(segments * 8.0 / 13.0)));
        rig.headSegments = std::max(1, std::min(segments - rig.tailSegments, int(std::lround(segments * 2.0 / 13.0))));
        rig.middleSegments = segments - rig.tailSegments - rig.headSegments;
        if (rig.middleSegments < 0) { rig.tailSegments += rig.middleSegments; rig.middleSegments = 0; }
    }
    if (const YAML::Node c = root["contraction_fraction"]) {
        rig.contractionFraction = r.number(c, "contraction_fraction");
        if (!(rig.contractionFraction > 0.0 && rig.contractionFraction < 1.0)) {
            r.fail(c, "contraction_fraction", "must be between 0 and 1 (exclusive)");
        }
    }
    if (const YAML::Node s = root["spacing"]) rig.spacing = r.positive(s, "spacing");
    if (const YAML::Node m = root["max_step_fraction"]) rig.maxStepFraction = r.positive(m, "max_step_fraction");
    if (const YAML::Node ring = root["ring"]) {
        r.checkFields(ring, "ring", {"count", "radius", "size", "weight", "n"});
        if (const YAML::Node c = ring["count"]) rig.ringKeys = r.integer(c, "ring.count", 0);
        if (const YAML::Node v = ring["radius"]) rig.ringRadius = r.positive(v, "ring.radius");
        if (const YAML::Node v = ring["size"]) rig.ringSize = r.positive(v, "ring.size");
        if (const YAML::Node v = ring["weight"]) rig.ringWeight = r.positive(v, "ring.weight");
        if (const YAML::Node v = ring["n"]) rig.ringExponent = r.positive(v, "ring.n");
    }
    if (const YAML::Node m = root["magic"]) {
        rig.magic = r.positive(m, "magic");
        if (rig.magic >= 1.0) r.fail(m, "magic", "must be below 1, or no segment reaches it");
    }
    if (const YAML::Node k = root["kernel"]) {
        const auto type = kernelFromName(r.string(k, "kernel"));
        if (!type) r.fail(k, "kernel", "unknown kernel '" + k.Scalar() + "' (expected wyvill, quartic, hermite or blinn)");
        rig.kernel = *type;
    }
    if (const YAML::Node h = root["voxel_size"]) rig.voxelSize = r.positive(h, "voxel_size");
    if (const YAML::Node c = root["color"]) rig.color = r.vec3(c, "color");

    const double body = bodyLengthOf(rig.segments, rig.spacing);
    if (rig.stepLength > rig.maxStepFraction * body) {
        const YAML::Node at = root["step_length"] ? root["step_length"] : root;
        r.fail(at, "step_length", maxStepMessage(rig, body));
    }
    return rig;
}

WormRig readWormRig(const std::string& path)
{
    return parseWormRig(readInputFile(path, "rig"), path);
}

WormModel::WormModel(WormRig rig)
    : mRig(std::move(rig))
{
    const WormRig& r = mRig;
    const auto fail = [&](const std::string& what) { throw InputError(r.source + ": " + what); };
    if (r.segments.size() < 2) fail("a larva needs at least 2 segments");
    if (r.tailSegments < 1 || r.headSegments < 1 || r.middleSegments < 0
        || std::size_t(r.tailSegments + r.middleSegments + r.headSegments) != r.segments.size()) {
        fail("group sizes must be ≥ 1 (tail, head), ≥ 0 (middle) and sum to the segment count");
    }
    if (!(r.stepLength > 0.0 && r.stepTime > 0.0 && r.frameRate > 0.0 && r.steps >= 1)) {
        fail("step length, step time, frame rate and steps must be positive");
    }
    if (!(r.contractionFraction > 0.0 && r.contractionFraction < 1.0)) fail("contraction_fraction must be in (0, 1)");
    if (!(r.magic > 0.0 && r.magic < 1.0)) fail("magic must be in (0, 1)");
    const Vec3d flat(r.direction[0], 0.0, r.direction[2]);
    if (!(flat.length() > 0.0) || std::abs(r.direction[1]) > 1e-9 * r.direction.length()) {
        fail("direction must lie in the ground plane (y = 0)");
    }
    mDirection = flat.unit();
    mUp = Vec3d(0.0, 1.0, 0.0);
    mSide = mDirection.cross(mUp);  // u_b of each key: u_a (up) × u_b = u_c (direction)

    mRestBody = bodyLengthOf(r.segments, r.spacing);
    if (r.stepLength > maxStep()) fail(maxStepMessage(r, mRestBody));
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

double WormModel::contraction(double t) const
{
    return 0.5 * mRig.stepLength * (1.0 - std::cos(M_PI * std::clamp(t / contractionTime(), 0.0, 1.0)));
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
        packet0 = 0.5 * mTotalCompression * (1.0 - std::cos(M_PI * u));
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

std::vector<Key> WormModel::segmentKeys(const SegmentPose& segment, double height) const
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
    std::vector<Key> keys{main};
    // The tyre ring: sub-keys around the middle, the first straight down.
    for (int k = 0; k < r.ringKeys; ++k) {
        const double angle = 2.0 * M_PI * k / r.ringKeys;
        const Vec3d offset = (-mUp * std::cos(angle) + mSide * std::sin(angle)) * (r.ringRadius * segment.axes[0]);
        Key ring = main;
        ring.shape = Shape::Superellipsoid;
        ring.n = r.ringExponent;
        ring.center = main.center + offset;
        ring.axes = Vec3d(r.ringSize * segment.axes[0], r.ringSize * segment.axes[0], segment.axes[2]);
        ring.weight = r.ringWeight;
        ring.color = r.color * 0.85;
        keys.push_back(ring);
    }
    return keys;
}

double WormModel::lowestCrossing(const FieldSampler& field, const Vec3d& top, double radius) const
{
    // Up from below (outside) to the first point inside: the lowest crossing,
    // under any waist between the main key and the bottom ring key.
    const double step = 0.05 * radius;
    if (field.value(top) < mRig.magic) return top[1];  // not inside here: no bottom to find on this line
    double reach = 2.0 * radius;
    while (field.value(top - mUp * reach) >= mRig.magic) reach *= 2.0;  // start from outside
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
    std::vector<Key> keys;
    const double tolerance = 1e-7 * mRestBody;
    for (int round = 0; round < 20; ++round) {
        keys.clear();
        for (std::size_t i = 0; i < n; ++i) {
            const std::vector<Key> segment = segmentKeys(pose.segments[i], heights[i]);
            keys.insert(keys.end(), segment.begin(), segment.end());
        }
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
        if (worst < tolerance) break;
    }
    keys.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const std::vector<Key> segment = segmentKeys(pose.segments[i], heights[i]);
        keys.insert(keys.end(), segment.begin(), segment.end());
    }
    return keys;
}

Scene WormModel::crawlScene() const
{
    const WormRig& r = mRig;
    Scene scene;
    scene.source = r.source;
    scene.magic = r.magic;
    scene.voxelSize = r.voxelSize;
    scene.frameRate = r.frameRate;
    const int frames = int(std::lround(r.steps * r.stepTime * r.frameRate));
    scene.frames.resize(std::size_t(frames) + 1);
    tbb::parallel_for(0, frames + 1, [&](int f) {
        scene.frames[f].number = f + 1;
        scene.frames[f].keys = keysOf(poseAt(f / r.frameRate));
    });

    // A three-quarter view from the side that holds the whole crawl.
    double radius = 0.0;
    for (const Vec3d& s : r.segments) radius = std::max(radius, s[0]);
    const double travel = mRestBody + r.steps * r.stepLength;
    const Vec3d start(r.start[0], 0.0, r.start[2]);
    scene.camera.specified = true;
    scene.camera.width = 960;
    scene.camera.height = 540;
    scene.camera.fovDegrees = 30.0;
    scene.camera.lookAt = start + mDirection * (0.5 * travel) + mUp * (0.4 * radius);
    const double halfWidth = 0.5 * travel + 2.0 * radius;
    const double tanHalfHorizontal = std::tan(0.5 * scene.camera.fovDegrees * M_PI / 180.0) * scene.camera.width
                                     / scene.camera.height;
    const double distance = halfWidth / tanHalfHorizontal * 1.1;
    scene.camera.position = scene.camera.lookAt + (mSide * 0.85 + mUp * 0.45 - mDirection * 0.2).unit() * distance;
    Light sun;
    sun.direction = (-mUp * 1.0 + mSide * 0.4 + mDirection * 0.3).unit();
    sun.intensity = 1.0;
    Light fill;
    fill.direction = (-mUp * 0.6 - mSide * 0.5 - mDirection * 0.4).unit();
    fill.intensity = 0.3;
    scene.lights = {sun, fill};
    scene.render.samples = 4;
    scene.render.shadows = true;
    scene.ground.enabled = true;
    scene.ground.height = 0.0;
    return scene;
}

} // namespace softvdb
