#include "softvdb/scene/SceneWriter.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/FramePattern.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace softvdb {

namespace {

// Seventeen significant digits: doubles survive the round trip exactly.
std::string num(double v) { return fmt::format("{:.17g}", v); }
std::string vec(const Vec3d& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

// A YAML double-quoted scalar; ids hold no control characters (the reader
// refuses them), so only the quote and the backslash need escaping.
std::string quoted(const std::string& text)
{
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string keyLine(const Key& key)
{
    std::string line = "{shape: " + std::string(shapeName(key.shape)) + ", center: " + vec(key.center);
    const ShapeTraits& traits = shapeTraits(key.shape);
    if (traits.takesRadius)
        line += ", radius: " + num(key.axes[0]);
    else
        line += ", axes: " + vec(key.axes);
    if (traits.takesN) line += ", n: " + num(key.n);
    if (traits.takesExponents) line += ", exponents: " + vec(key.exponents);
    if (traits.hasKernel) {
        line += ", kernel: " + std::string(kernelName(key.kernel.type()));
        const KernelParameter& parameter = kernelTable()[std::size_t(key.kernel.type())].parameter;
        if (parameter.present) line += ", " + std::string(parameter.name) + ": " + num(key.kernel.parameter());
    }
    if (key.worldFromLocal != Mat3d::identity()) {
        line += ", frame: {a: " + vec(key.worldFromLocal.col(0)) + ", b: " + vec(key.worldFromLocal.col(1)) + "}";
    }
    if (key.sign < 0.0) line += ", sign: -1";
    if (key.weight != 1.0) line += ", weight: " + num(key.weight);
    line += ", color: " + vec(key.color);
    if (!key.id.empty()) line += ", id: " + quoted(key.id);
    line += "}";
    return line;
}

// A file name as a YAML double-quoted scalar: names may hold any byte but
// NUL, so control characters are written as \xNN escapes.
std::string quotedPath(const std::string& path)
{
    std::string out = "\"";
    for (const char c : path) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\')
            out += std::string("\\") + c;
        else if (u < 0x20 || u == 0x7f)
            out += fmt::format("\\x{:02x}", u);
        else
            out += c;
    }
    return out + "\"";
}

// A particle source, its file absolute: the reader takes a relative name
// from the scene's folder, and the written scene may live elsewhere.
std::string particleLine(const ParticleSource& source)
{
    std::error_code error;
    const std::filesystem::path absolute = std::filesystem::absolute(source.file, error);
    const ParticleFieldSettings& s = source.settings;
    std::string line = "{file: " + quotedPath(error ? source.file : absolute.lexically_normal().string());
    if (s.radius) line += ", radius: " + num(*s.radius);
    line += ", support_radius: " + num(s.supportRadii);
    line += std::string(", volume: ") + (s.volume == ParticleVolume::Rest ? "rest" : "density");
    line += ", kernel: " + std::string(kernelName(s.kernel));
    if (s.anisotropy) {
        const AnisotropySettings& a = *s.anisotropy;
        line += ", anisotropy: {neighbour_radius: " + num(a.neighbourRadius) + ", max_ratio: " + num(a.maxRatio)
            + ", min_neighbours: " + std::to_string(a.minNeighbours) + ", smoothing: " + num(a.smoothing) + "}";
    }
    if (source.color) line += ", color: " + vec(*source.color);
    return line + "}";
}

std::string cameraLine(const Camera& c)
{
    return "{position: " + vec(c.position) + ", look_at: " + vec(c.lookAt) + ", up: " + vec(c.up) + ", fov: "
        + num(c.fovDegrees) + ", resolution: [" + std::to_string(c.width) + ", " + std::to_string(c.height) + "]}";
}

void writeKeys(std::ostream& out, const std::vector<Key>& keys, const std::string& indent)
{
    for (const Key& key : keys) out << indent << "- " << keyLine(key) << "\n";
}

} // namespace

void writeSceneYaml(std::ostream& out, const Scene& scene, const std::string& description)
{
    const auto moving = [](const std::vector<Key>& keys) {
        return std::any_of(keys.begin(), keys.end(), [](const Key& k) { return k.velocity.has_value(); });
    };
    if (moving(scene.keys)
        || std::any_of(scene.frames.begin(), scene.frames.end(), [&](const Frame& f) { return moving(f.keys); })) {
        throw InputError("a scene file cannot hold the particles' velocities (keys have none): write the particles "
                         "to a PLY with vx vy vz, or a VTK with a velocity array, and name it under particles:");
    }
    if (!description.empty()) {
        std::string quoted;
        for (char c : description) {
            if (c == '"' || c == '\\') quoted += '\\';
            quoted += c == '\n' ? ' ' : c;
        }
        out << "description: \"" << quoted << "\"\n";
    }
    out << "magic: " << num(scene.magic) << "\nvoxel_size: " << num(scene.voxelSize) << "\n";
    if (scene.contactMagic) out << "contact_magic: " << num(*scene.contactMagic) << "\n";
    // A # pattern source makes the frames itself, one a file, each with the
    // scene's own keys: those are written as the keys, and no frames.
    const bool framesFromFiles = std::any_of(scene.particles.begin(), scene.particles.end(),
                                             [](const ParticleSource& s) { return hasFramePattern(s.file); });
    const std::vector<Key>& ownKeys = framesFromFiles && scene.animated() ? scene.frames.front().keys : scene.keys;
    if (!scene.animated() || framesFromFiles || !scene.keys.empty()) {
        out << "keys:" << (ownKeys.empty() ? " []" : "") << "\n";
        writeKeys(out, ownKeys, "  ");
    }
    if (!scene.particles.empty()) {
        out << "particles:\n";
        for (const ParticleSource& source : scene.particles) out << "  - " << particleLine(source) << "\n";
    }
    if (scene.camera.specified) out << "camera: " << cameraLine(scene.camera) << "\n";
    if (!scene.lights.empty()) {
        out << "lights:\n";
        for (const Light& l : scene.lights) {
            if (l.kind == Light::Kind::Sky) {
                out << "  - {sky: {color: " << vec(l.color) << ", ground_color: " << vec(l.groundColor)
                    << ", intensity: " << num(l.intensity) << ", samples: " << l.samples << "}}\n";
                continue;
            }
            const bool directional = l.kind == Light::Kind::Directional;
            out << "  - {" << (directional ? "direction: " + vec(l.direction) : "position: " + vec(l.position))
                << ", color: " << vec(l.color) << ", intensity: " << num(l.intensity);
            if (l.size > 0.0) out << (directional ? ", angle: " : ", radius: ") << num(l.size);
            if (l.samples != 16) out << ", samples: " << l.samples;
            out << "}\n";
        }
    }
    out << "render: {samples: " << scene.render.samples << ", shadows: " << (scene.render.shadows ? "true" : "false")
        << ", ambient_occlusion: " << scene.render.ambientOcclusionSamples << ", ambient: " << num(scene.render.ambient)
        << ", color_sharpness: " << num(scene.render.colorSharpness);
    if (scene.render.shutter) {
        out << ", shutter: [" << num(scene.render.shutter->first) << ", " << num(scene.render.shutter->second) << "]";
    }
    if (!scene.render.passes.empty()) {
        out << ", passes: [";
        for (std::size_t i = 0; i < scene.render.passes.size(); ++i) {
            out << (i ? ", " : "") << renderPassName(scene.render.passes[i]);
        }
        out << "]";
    }
    out << "}\n";
    if (scene.ground.enabled) {
        out << "ground: {height: " << num(scene.ground.height) << ", color: " << vec(scene.ground.color)
            << (scene.ground.matte ? ", matte: true" : "") << "}\n";
    }
    if (scene.exports.up != UpAxis::Y || scene.exports.velocity != VelocityUnit::Second) {
        out << "export: {up: " << upAxisName(scene.exports.up)
            << ", velocity_unit: " << velocityUnitName(scene.exports.velocity) << "}\n";
    }
    if (scene.animated() && !framesFromFiles) {
        out << "frames:\n  rate: " << num(scene.frameRate) << "\n  list:\n";
        for (const Frame& frame : scene.frames) {
            out << "    - frame: " << frame.number << "\n";
            if (frame.camera) out << "      camera: " << cameraLine(*frame.camera) << "\n";
            out << "      keys:" << (frame.keys.empty() ? " []" : "") << "\n";
            writeKeys(out, frame.keys, "        ");
        }
    }
}

void writeScene(const std::string& path, const Scene& scene, const std::string& description)
{
    std::ostringstream text;
    writeSceneYaml(text, scene, description);
    AtomicFile output(path);
    output.write(text.str().data(), text.str().size());
    output.commit();
}

} // namespace softvdb
