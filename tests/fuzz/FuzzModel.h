#pragma once
// What the fuzz harnesses check beyond "no crash, no hang, no unexpected
// exception": a scene written by SceneWriter reads back to the same model,
// bit for bit.

#include <softvdb/core/Error.h>
#include <softvdb/scene/Scene.h>
#include <softvdb/scene/SceneReader.h>
#include <softvdb/scene/SceneWriter.h>

#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

namespace softvdb::fuzz {

/// Aborts (the fuzzer's signal of a finding) with a message.
[[noreturn]] inline void finding(const std::string& what)
{
    std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
    std::abort();
}

inline bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool sameBits(const Vec3d& a, const Vec3d& b)
{
    return sameBits(a[0], b[0]) && sameBits(a[1], b[1]) && sameBits(a[2], b[2]);
}

inline void expectSameKey(const Key& a, const Key& b, const std::string& where)
{
    bool same = a.shape == b.shape && a.kernel.type() == b.kernel.type()
        && sameBits(a.kernel.blobbiness(), b.kernel.blobbiness()) && sameBits(a.center, b.center)
        && sameBits(a.axes, b.axes) && sameBits(a.n, b.n) && sameBits(a.exponents, b.exponents)
        && sameBits(a.sign, b.sign) && sameBits(a.weight, b.weight) && sameBits(a.color, b.color) && a.id == b.id;
    for (int c = 0; c < 3; ++c) same = same && sameBits(a.worldFromLocal.col(c), b.worldFromLocal.col(c));
    if (!same) finding("round trip changed " + where);
}

/// scene → writer → reader gives the same model.
inline void expectRoundTrip(const Scene& scene)
{
    std::ostringstream out;
    writeSceneYaml(out, scene, "fuzz round trip");
    Scene back;
    try {
        back = parseSceneYaml(out.str(), "round-trip.yaml");
    } catch (const Error& e) {
        finding(std::string("a written scene does not read back: ") + e.what() + "\n" + out.str());
    }
    if (!sameBits(back.magic, scene.magic) || !sameBits(back.voxelSize, scene.voxelSize)
        || back.keys.size() != scene.keys.size() || back.frames.size() != scene.frames.size()
        || back.lights.size() != scene.lights.size() || back.camera.specified != scene.camera.specified
        || back.ground.enabled != scene.ground.enabled || back.ground.matte != scene.ground.matte
        || back.render.samples != scene.render.samples || back.render.shadows != scene.render.shadows
        || back.render.ambientOcclusionSamples != scene.render.ambientOcclusionSamples
        || back.render.passes != scene.render.passes || back.render.shutter != scene.render.shutter
        || back.render.ambient != scene.render.ambient || back.render.colorSharpness != scene.render.colorSharpness
        || back.contactMagic.has_value() != scene.contactMagic.has_value() || back.exports.up != scene.exports.up
        || back.exports.velocity != scene.exports.velocity) {
        finding("round trip changed the scene's settings\n" + out.str());
    }
    for (std::size_t k = 0; k < scene.keys.size(); ++k)
        expectSameKey(scene.keys[k], back.keys[k], "keys[" + std::to_string(k) + "]");
    for (std::size_t f = 0; f < scene.frames.size(); ++f) {
        if (scene.frames[f].camera.has_value() != back.frames[f].camera.has_value())
            finding("round trip changed a frame camera");
        if (scene.frames[f].number != back.frames[f].number
            || scene.frames[f].keys.size() != back.frames[f].keys.size()) {
            finding("round trip changed frame " + std::to_string(f));
        }
        for (std::size_t k = 0; k < scene.frames[f].keys.size(); ++k) {
            expectSameKey(scene.frames[f].keys[k], back.frames[f].keys[k], "a frame's key");
        }
    }
    // Particle sources: their settings to the bit (the file is written
    // absolute, so its name may change).
    if (back.particles.size() != scene.particles.size())
        finding("round trip changed the particle sources\n" + out.str());
    for (std::size_t p = 0; p < scene.particles.size(); ++p) {
        const ParticleFieldSettings& a = scene.particles[p].settings;
        const ParticleFieldSettings& b = back.particles[p].settings;
        bool same = a.radius.has_value() == b.radius.has_value() && (!a.radius || sameBits(*a.radius, *b.radius))
            && sameBits(a.supportRadii, b.supportRadii) && a.volume == b.volume && a.kernel == b.kernel
            && a.anisotropy.has_value() == b.anisotropy.has_value()
            && scene.particles[p].color.has_value() == back.particles[p].color.has_value();
        if (same && a.anisotropy) {
            same = sameBits(a.anisotropy->neighbourRadius, b.anisotropy->neighbourRadius)
                && sameBits(a.anisotropy->maxRatio, b.anisotropy->maxRatio)
                && a.anisotropy->minNeighbours == b.anisotropy->minNeighbours
                && sameBits(a.anisotropy->smoothing, b.anisotropy->smoothing);
        }
        if (same && scene.particles[p].color) same = sameBits(*scene.particles[p].color, *back.particles[p].color);
        if (!same) finding("round trip changed particles[" + std::to_string(p) + "]\n" + out.str());
    }
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        const Light& a = scene.lights[l];
        const Light& b = back.lights[l];
        if (a.kind != b.kind || !sameBits(a.direction, b.direction) || !sameBits(a.position, b.position)
            || !sameBits(a.color, b.color) || !sameBits(a.intensity, b.intensity)
            || !sameBits(a.groundColor, b.groundColor) || !sameBits(a.size, b.size) || a.samples != b.samples) {
            finding("round trip changed a light");
        }
    }
    if (scene.camera.specified) {
        const Camera& a = scene.camera;
        const Camera& b = back.camera;
        if (!sameBits(a.position, b.position) || !sameBits(a.lookAt, b.lookAt) || !sameBits(a.up, b.up)
            || !sameBits(a.fovDegrees, b.fovDegrees) || a.width != b.width || a.height != b.height) {
            finding("round trip changed the camera");
        }
    }
    if (scene.ground.enabled
        && (!sameBits(scene.ground.height, back.ground.height) || !sameBits(scene.ground.color, back.ground.color))) {
        finding("round trip changed the ground");
    }
}

} // namespace softvdb::fuzz
