#include "softvdb/scene/FrameMotion.h"

#include "softvdb/core/Error.h"

#include <cmath>
#include <unordered_map>

namespace softvdb {

namespace {

std::string keyName(const Key& key, std::size_t index)
{
    return key.id.empty() ? "key " + std::to_string(index) + " (no id)" : "key '" + key.id + "'";
}

} // namespace

FrameMotion::FrameMotion(const Scene& scene, int frame) : mKeys(scene.keysOfFrame(frame))
{
    if (!scene.animated()) return;
    // The next listed frame by number, or the previous one for the last.
    const Frame* next = nullptr;
    const Frame* previous = nullptr;
    for (const Frame& f : scene.frames) {
        if (f.number > frame && (!next || f.number < next->number)) next = &f;
        if (f.number < frame && (!previous || f.number > previous->number)) previous = &f;
    }
    const Frame* other = next ? next : previous;
    if (!other) return;
    mFrames = double(other->number - frame);

    std::unordered_map<std::string, std::size_t> byId;
    for (std::size_t k = 0; k < other->keys.size(); ++k) {
        if (!other->keys[k].id.empty()) byId.emplace(other->keys[k].id, k);
    }
    std::vector<Key> partners;
    partners.reserve(mKeys.size());
    for (std::size_t k = 0; k < mKeys.size(); ++k) {
        const Key& key = mKeys[k];
        const Key* partner = nullptr;
        if (!key.id.empty()) {
            const auto it = byId.find(key.id);
            if (it != byId.end()) partner = &other->keys[it->second];
        } else if (k < other->keys.size() && other->keys[k].id.empty()) {
            partner = &other->keys[k];
        }
        if (!partner) {
            throw InputError((scene.source.empty() ? "" : scene.source + ": ") + "frame " + std::to_string(frame) + "'s " + keyName(key, k) + " is not in frame "
                             + std::to_string(other->number) + ", the frame its motion is taken to; give the key "
                             "the same id in both");
        }
        partners.push_back(*partner);
    }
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
