#include "softvdb/anim/WormRig.h"

#include "softvdb/core/InputFile.h"
#include "softvdb/core/Limits.h"
#include "softvdb/scene/YamlReader.h"

#include <fmt/format.h>

#include <cmath>

namespace softvdb {

std::vector<Vec3d> WormRig::seedSegments()
{
    return {{12.05, 12.05, 3.05}, {12.25, 12.25, 3.35}, {12.9, 12.9, 3.6}, {13.6, 13.6, 4.0}, {14.6, 14.6, 4.6},
            {14.6, 14.6, 5.5},    {15.7, 15.7, 6.0},    {16.6, 16.6, 6.8}, {18.2, 18.2, 8.2}, {18.8, 18.8, 8.8},
            {17.5, 17.5, 7.5},    {14.0, 14.0, 4.8},    {6.0, 6.0, 6.0}};
}

double restBodyLengthOf(const WormRig& rig)
{
    double sum = 0.0;
    for (const Vec3d& s : rig.segments) sum += 2.0 * rig.spacing * s[2];
    return sum;
}

void checkRig(const WormRig& r)
{
    const int segments = int(r.segments.size());
    if (segments < 2) throw RigError("segments", "a larva needs at least 2 segments");
    if (r.tailSegments < 1 || r.headSegments < 1 || r.middleSegments < 0
        || r.tailSegments + r.middleSegments + r.headSegments != segments) {
        throw RigError("groups",
                       fmt::format("tail (≥ 1) + middle (≥ 0) + head (≥ 1) must be the segment count, {}", segments));
    }
    if (!(r.stepLength > 0.0)) throw RigError("step_length", "must be > 0");
    if (!(r.stepTime > 0.0)) throw RigError("step_time", "must be > 0");
    if (!(r.frameRate > 0.0)) throw RigError("frame_rate", "must be > 0");
    if (r.steps < 1) throw RigError("steps", "must be ≥ 1");
    if (!(r.contractionFraction > 0.0 && r.contractionFraction < 1.0)) {
        throw RigError("contraction_fraction", "must be between 0 and 1 (exclusive)");
    }
    if (!(r.magic > 0.0 && r.magic < 1.0)) throw RigError("magic", "must be below 1, or no segment reaches it");
    if (std::abs(r.direction[1]) > 1e-9 * r.direction.length() || std::hypot(r.direction[0], r.direction[2]) == 0.0) {
        throw RigError("direction", "must lie in the ground plane (y = 0)");
    }
    const double body = restBodyLengthOf(r);
    if (!std::isfinite(body)) throw RigError("segments", "the body's rest length is not finite");
    if (r.stepLength > r.maxStepFraction * body) {
        throw RigError("step_length",
                       fmt::format("step length {:g} exceeds the maximum step {:.4g} (max_step_fraction {:g} of the "
                                   "rest body length {:.4g})",
                                   r.stepLength, r.maxStepFraction * body, r.maxStepFraction, body));
    }
    // The tail absorbs the step: segment i compresses by P·ℓ_i / Σ_tail ℓ at
    // most, which must leave it a length.
    double tail = 0.0;
    for (int i = 0; i < r.tailSegments; ++i) tail += 2.0 * r.spacing * r.segments[std::size_t(i)][2];
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
        const double length = 2.0 * r.spacing * r.segments[i][2];
        if (!(r.stepLength * length / tail < length)) {
            throw RigError("step_length",
                           fmt::format("a step of {:g} would compress segment {} past its length: the tail ({} "
                                       "segments, rest length {:.4g}) must be longer than the step",
                                       r.stepLength, i + 1, r.tailSegments, tail));
        }
    }
    const double frames = std::round(r.steps * r.stepTime * r.frameRate) + 1.0;
    if (!(frames <= double(kMaxFrames))) {
        throw RigError("frame_rate",
                       fmt::format("steps · step_time · frame_rate gives {:.0f} frames, more than the {} "
                                   "a crawl may",
                                   frames, kMaxFrames));
    }
    const double keys = frames * double(r.segments.size()) * double(1 + r.ringKeys);
    if (keys > kMaxKeyInstances) {
        throw RigError("ring",
                       fmt::format("the crawl would hold {:.3g} keys over its {:.0f} frames, more than the {:g} "
                                   "a scene may",
                                   keys, frames, kMaxKeyInstances));
    }
}

WormRig parseWormRig(const std::string& text, const std::string& sourceName)
{
    const YAML::Node root = loadYaml(text, sourceName);
    const YamlReader r(sourceName);
    WormRig rig;
    rig.source = sourceName;
    if (!root || root.IsNull()) return rig; // an empty rig is the seed example
    r.checkFields(root, "",
                  {"description", "segments", "direction", "start", "step_length", "step_time", "steps", "frame_rate",
                   "groups", "contraction_fraction", "spacing", "max_step_fraction", "ring", "magic", "kernel",
                   "voxel_size", "color", "camera"});
    if (const YAML::Node d = root["description"]) r.string(d, "description");
    if (const YAML::Node list = root["segments"]) {
        if (!list.IsSequence() || list.size() < 2)
            r.fail(list, "segments", "expected a list of at least 2 [a, b, c] rows");
        if (list.size() > std::size_t(kMaxSegments)) {
            r.fail(list, "segments",
                   "has " + std::to_string(list.size()) + " rows, more than the " + std::to_string(kMaxSegments)
                       + " a rig may");
        }
        rig.segments.clear();
        for (std::size_t i = 0; i < list.size(); ++i) {
            rig.segments.push_back(
                r.vec3InRange(list[i], "segments[" + std::to_string(i) + "]", kMinKeySize, kMaxKeySize));
        }
    }
    if (const YAML::Node d = root["direction"]) rig.direction = r.direction(d, "direction");
    if (const YAML::Node s = root["start"]) rig.start = r.vec3(s, "start");
    if (const YAML::Node p = root["step_length"])
        rig.stepLength = r.inRange(p, "step_length", kMinKeySize, kMaxKeySize);
    if (const YAML::Node t = root["step_time"]) rig.stepTime = r.inRange(t, "step_time", 1e-3, 1e6);
    if (const YAML::Node s = root["steps"]) rig.steps = r.integerInRange(s, "steps", 1, kMaxSteps);
    if (const YAML::Node f = root["frame_rate"]) rig.frameRate = r.inRange(f, "frame_rate", 1e-3, kMaxFrameRate);
    const int segments = int(rig.segments.size());
    if (const YAML::Node g = root["groups"]) {
        r.checkFields(g, "groups", {"tail", "middle", "head"});
        rig.tailSegments = r.integer(r.required(g, "groups", "tail"), "groups.tail", 1);
        rig.middleSegments = r.integer(r.required(g, "groups", "middle"), "groups.middle", 0);
        rig.headSegments = r.integer(r.required(g, "groups", "head"), "groups.head", 1);
    } else if (root["segments"]) {
        // Scale the seed's 8 / 3 / 2 split to the segment count.
        rig.tailSegments = std::max(1, int(std::lround(segments * 8.0 / 13.0)));
        rig.headSegments = std::max(1, std::min(segments - rig.tailSegments, int(std::lround(segments * 2.0 / 13.0))));
        rig.middleSegments = segments - rig.tailSegments - rig.headSegments;
        if (rig.middleSegments < 0) {
            rig.tailSegments += rig.middleSegments;
            rig.middleSegments = 0;
        }
    }
    if (const YAML::Node c = root["contraction_fraction"])
        rig.contractionFraction = r.number(c, "contraction_fraction");
    if (const YAML::Node s = root["spacing"]) rig.spacing = r.inRange(s, "spacing", 0.01, 10.0);
    if (const YAML::Node m = root["max_step_fraction"])
        rig.maxStepFraction = r.inRange(m, "max_step_fraction", 1e-6, 1.0);
    if (const YAML::Node ring = root["ring"]) {
        r.checkFields(ring, "ring", {"count", "radius", "size", "weight", "n"});
        if (const YAML::Node c = ring["count"]) rig.ringKeys = r.integerInRange(c, "ring.count", 0, kMaxRingKeys);
        // In units of the main key's a: a ring larger than ten times the body
        // is no tyre.
        if (const YAML::Node v = ring["radius"]) rig.ringRadius = r.inRange(v, "ring.radius", 1e-3, 10.0);
        if (const YAML::Node v = ring["size"]) rig.ringSize = r.inRange(v, "ring.size", 1e-3, 10.0);
        if (const YAML::Node v = ring["weight"]) rig.ringWeight = r.inRange(v, "ring.weight", 1e-6, kMaxKeyWeight);
        if (const YAML::Node v = ring["n"]) rig.ringExponent = r.inRange(v, "ring.n", kMinExponent, kMaxExponent);
    }
    if (const YAML::Node m = root["magic"]) rig.magic = r.positive(m, "magic");
    if (const YAML::Node k = root["kernel"]) {
        const auto type = kernelFromName(r.string(k, "kernel"));
        if (!type) r.fail(k, "kernel", "unknown kernel '" + k.Scalar() + "' (expected " + kernelNameList() + ")");
        rig.kernel = *type;
    }
    if (const YAML::Node h = root["voxel_size"]) rig.voxelSize = r.positive(h, "voxel_size");
    if (const YAML::Node c = root["color"]) rig.color = r.vec3InRange(c, "color", 0.0, 1e6);
    if (const YAML::Node c = root["camera"]) {
        const std::string mode = r.string(c, "camera");
        if (mode == "fixed")
            rig.camera = WormRig::CameraMode::Fixed;
        else if (mode == "track")
            rig.camera = WormRig::CameraMode::Track;
        else
            r.fail(c, "camera", "unknown camera '" + mode + "' (expected fixed or track)");
    }

    try {
        checkRig(rig);
    } catch (const RigError& e) {
        // At the field at fault, or at the top when the rig left it at its default.
        const YAML::Node at = root[e.field()];
        r.fail(at ? at : root, e.field(), e.what());
    }
    return rig;
}

WormRig readWormRig(const std::string& path) { return parseWormRig(readInputFile(path, "rig"), path); }

} // namespace softvdb
