#include "softvdb/scene/FrameMotion.h"

#include "softvdb/core/Error.h"

#include <openvdb/math/Quat.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace softvdb {

namespace {

std::string keyName(const Key& key, std::size_t index)
{
    return key.id.empty() ? "key " + std::to_string(index) + " (no id)" : "key '" + key.id + "'";
}

/// The listed frames around a time: a ≤ time < b (b null past the last;
/// a null before the first).
std::pair<const Frame*, const Frame*> around(const Scene& scene, double time)
{
    const Frame* a = nullptr;
    const Frame* b = nullptr;
    for (const Frame& f : scene.frames) {
        if (f.number <= time && (!a || f.number > a->number)) a = &f;
        if (f.number > time && (!b || f.number < b->number)) b = &f;
    }
    return {a, b};
}

/// Each key of `from` with its partner in `to`, by id or by index.
std::vector<const Key*> partnersOf(const Scene& scene, const Frame& from, const Frame& to)
{
    std::unordered_map<std::string, std::size_t> byId;
    for (std::size_t k = 0; k < to.keys.size(); ++k) {
        if (!to.keys[k].id.empty()) byId.emplace(to.keys[k].id, k);
    }
    std::vector<const Key*> partners;
    partners.reserve(from.keys.size());
    for (std::size_t k = 0; k < from.keys.size(); ++k) {
        const Key& key = from.keys[k];
        const Key* partner = nullptr;
        if (!key.id.empty()) {
            const auto it = byId.find(key.id);
            if (it != byId.end()) partner = &to.keys[it->second];
        } else if (k < to.keys.size() && to.keys[k].id.empty()) {
            partner = &to.keys[k];
        }
        if (!partner) {
            throw InputError((scene.source.empty() ? "" : scene.source + ": ") + "frame " + std::to_string(from.number)
                             + "'s " + keyName(key, k) + " is not in frame " + std::to_string(to.number)
                             + ", the frame its motion is taken to; give the key the same id in both");
        }
        partners.push_back(partner);
    }
    return partners;
}

} // namespace

std::vector<Key> keysAt(const Scene& scene, double time)
{
    if (!scene.animated()) return scene.keys;
    const auto [a, b] = around(scene, time);
    if (!a) return b->keys; // before the first listed frame
    if (!b || time == a->number) return a->keys;
    const std::vector<const Key*> partners = partnersOf(scene, *a, *b);
    // A key that appears in the later frame has no place between the two:
    // leaving it out would drop it from its own frame's blur.
    std::vector<char> partnered(b->keys.size(), 0);
    for (const Key* partner : partners) partnered[std::size_t(partner - b->keys.data())] = 1;
    for (std::size_t k = 0; k < b->keys.size(); ++k) {
        if (partnered[k]) continue;
        throw InputError((scene.source.empty() ? "" : scene.source + ": ") + "frame " + std::to_string(b->number)
                         + "'s " + keyName(b->keys[k], k) + " is not in frame " + std::to_string(a->number)
                         + ", the frame its motion between the two is taken from; give the key the same id in both");
    }
    const double u = (time - a->number) / double(b->number - a->number);
    std::vector<Key> keys = a->keys;
    for (std::size_t k = 0; k < keys.size(); ++k) {
        Key& key = keys[k];
        const Key& to = *partners[k];
        key.center = key.center + (to.center - key.center) * u;
        key.axes = key.axes + (to.axes - key.axes) * u;
        key.weight = key.weight + (to.weight - key.weight) * u;
        key.color = key.color + (to.color - key.color) * u;
        const Mat3d turned = openvdb::math::slerp<double>(key.worldFromLocal, to.worldFromLocal, u);
        key.worldFromLocal = rotationFromAxes(turned.col(0), turned.col(1));
    }
    return keys;
}

bool hasOwnVelocities(const std::vector<Key>& keys)
{
    return std::any_of(keys.begin(), keys.end(), [](const Key& key) { return key.velocity.has_value(); });
}

std::vector<Key> keysAt(const Scene& scene, int frame, double offset)
{
    if (scene.animated()) return keysAt(scene, frame + offset);
    std::vector<Key> keys = scene.keys;
    if (offset == 0.0) return keys;
    const double frames = offset / scene.frameRate;
    for (Key& key : keys) {
        if (key.velocity) key.center = key.center + *key.velocity * frames;
    }
    return keys;
}

Camera cameraAt(const Scene& scene, double time)
{
    if (!scene.animated()) return scene.camera;
    const auto [a, b] = around(scene, time);
    if (!a) return scene.cameraOfFrame(b->number);
    const Camera& from = scene.cameraOfFrame(a->number);
    if (!b || time == a->number) return from;
    const Camera& to = scene.cameraOfFrame(b->number);
    if (!from.specified || !to.specified) return from;
    const double u = (time - a->number) / double(b->number - a->number);
    Camera camera = from;
    camera.position = from.position + (to.position - from.position) * u;
    camera.lookAt = from.lookAt + (to.lookAt - from.lookAt) * u;
    camera.up = from.up + (to.up - from.up) * u;
    camera.fovDegrees = from.fovDegrees + (to.fovDegrees - from.fovDegrees) * u;
    return camera;
}

FrameMotion::FrameMotion(const Scene& scene, int frame)
    : mOtherFrame(frame)
{
    // The keys are copied only for a motion: a still frame of a million
    // particles would hold a second 300 MB of them for nothing.
    const std::vector<Key>& keys = scene.keysOfFrame(frame);
    if (!scene.animated()) {
        if (!hasOwnVelocities(keys)) return;
        mKeys = keys;
        mOtherFrame = frame + 1;
        mOther = keysAt(scene, frame, 1.0);
        return;
    }
    // The next listed frame by number, or the previous one for the last.
    const Frame* next = nullptr;
    const Frame* previous = nullptr;
    for (const Frame& f : scene.frames) {
        if (f.number > frame && (!next || f.number < next->number)) next = &f;
        if (f.number < frame && (!previous || f.number > previous->number)) previous = &f;
    }
    const Frame* other = next ? next : previous;
    if (!other) return;
    mOtherFrame = other->number;
    mFrames = double(other->number - frame);

    const Frame* self = nullptr;
    for (const Frame& f : scene.frames) {
        if (f.number == frame) self = &f;
    }
    std::vector<Key> partners;
    for (const Key* partner : partnersOf(scene, *self, *other)) partners.push_back(*partner);
    mKeys = keys;
    mOther = std::move(partners);
}

Vec3d FrameMotion::keyVelocity(std::size_t k, const Vec3d& world) const
{
    if (!mOther) return Vec3d(0.0);
    const Key& a = mKeys[k];
    const Key& b = (*mOther)[k];
    const Vec3d local = a.localFromWorld(world);
    const Vec3d u(local[0] / a.axes[0], local[1] / a.axes[1], local[2] / a.axes[2]);
    const Vec3d moved = b.center + b.worldFromLocal * Vec3d(u[0] * b.axes[0], u[1] * b.axes[1], u[2] * b.axes[2]);
    return (moved - world) / mFrames;
}

Vec3d FrameMotion::velocity(const FieldSampler& sampler, const Vec3d& world) const
{
    if (!mOther) return Vec3d(0.0);
    Vec3d sum(0.0);
    double total = 0.0;
    sampler.forEachKeyAt(world, [&](std::uint32_t k) {
        const double share = std::abs(sampler.evaluators()[k].value(world));
        if (!(share > 0.0)) return;
        sum += keyVelocity(k, world) * share;
        total += share;
    });
    return total > 0.0 ? sum / total : Vec3d(0.0);
}

} // namespace softvdb
