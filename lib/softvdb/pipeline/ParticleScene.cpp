#include "softvdb/pipeline/ParticleScene.h"

#include "softvdb/core/Defaults.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/FramePattern.h"
#include "softvdb/io/ParticleIO.h"
#include "softvdb/scene/SceneReader.h"

#include <algorithm>
#include <filesystem>
#include <set>

namespace softvdb {

namespace {
namespace fs = std::filesystem;

/// The frame numbers of the files a `#` pattern matches in its folder.
std::vector<int> patternFrames(const std::string& pattern)
{
    const fs::path p(pattern);
    const std::string name = p.filename().string();
    const std::size_t last = name.find_last_of('#');
    const std::size_t first = name.find_last_not_of('#', last);
    const std::size_t begin = first == std::string::npos ? 0 : first + 1;
    const std::string prefix = name.substr(0, begin), suffix = name.substr(last + 1);
    const std::size_t width = last + 1 - begin;
    const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::set<int> frames;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string entry = it->path().filename().string();
        if (entry.size() < prefix.size() + suffix.size() + width || entry.compare(0, prefix.size(), prefix) != 0
            || entry.compare(entry.size() - suffix.size(), suffix.size(), suffix) != 0) {
            continue;
        }
        const std::string digits = entry.substr(prefix.size(), entry.size() - prefix.size() - suffix.size());
        if (digits.size() < width || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
            continue;
        const int frame = std::stoi(digits);
        if (expandFramePattern(pattern, frame) == (folder / entry).string()
            || expandFramePattern(pattern, frame) == entry) {
            frames.insert(frame);
        }
    }
    return std::vector<int>(frames.begin(), frames.end());
}

void applyParticleOverrides(ParticleFieldSettings& s, const ParticleOverrides& o)
{
    if (o.radius) s.radius = *o.radius;
    if (o.supportRadii) s.supportRadii = *o.supportRadii;
    if (o.volume) s.volume = *o.volume;
    if (o.anisotropic && !s.anisotropy) s.anisotropy = AnisotropySettings{};
}

/// A sequence's frames: the numbers of the files its sources' patterns
/// match, each frame holding the scene's own keys. A number one source has
/// and another lacks is still a frame; its job names the missing file.
void framesFromPatterns(Scene& scene)
{
    std::set<int> numbers;
    for (const ParticleSource& source : scene.particles) {
        if (!hasFramePattern(source.file)) continue;
        const std::vector<int> found = patternFrames(source.file);
        if (found.empty()) throw InputError("no particle file matches " + source.file);
        numbers.insert(found.begin(), found.end());
    }
    if (numbers.empty()) return;
    for (const int number : numbers) {
        Frame frame;
        frame.number = number;
        frame.keys = scene.keys; // the scene's own keys join every frame
        scene.frames.push_back(std::move(frame));
    }
    scene.keys.clear();
}

} // namespace

Scene openScene(const std::string& path, const ParticleOverrides& overrides, double maxMemoryBytes)
{
    if (!isParticleFile(path)) {
        Scene scene = readScene(path, maxMemoryBytes);
        for (ParticleSource& source : scene.particles) applyParticleOverrides(source.settings, overrides);
        framesFromPatterns(scene);
        return scene;
    }
    Scene scene;
    scene.source = path;
    ParticleSource source;
    source.file = path;
    applyParticleOverrides(source.settings, overrides);
    scene.magic = 0.6;
    scene.particles.push_back(source);
    framesFromPatterns(scene);
    // h = r/2: from the radius given, else the radii of the first frame
    // that has particles (a sequence may start before its emitter does).
    // Without any particle the voxel size is the default: nothing is made.
    std::optional<double> radius = source.settings.radius;
    for (std::size_t i = 0; !radius && i < (hasFramePattern(path) ? scene.frames.size() : 1); ++i) {
        const std::string file = hasFramePattern(path) ? expandFramePattern(path, scene.frames[i].number) : path;
        std::error_code ec;
        if (!fs::exists(file, ec)) continue; // that frame's job names it
        Particles particles = readParticles(file);
        if (particles.size() == 0) continue;
        if (particles.radii.empty()) {
            throw InputError(file + " gives no radius per particle: give one with --particle-radius");
        }
        std::nth_element(particles.radii.begin(), particles.radii.begin() + particles.radii.size() / 2,
                         particles.radii.end());
        radius = particles.radii[particles.radii.size() / 2];
    }
    scene.voxelSize = radius ? 0.5 * *radius : kDefaultVoxelSize;
    scene.voxelSizeChosen = true;
    return scene;
}

Scene openSceneText(const std::string& text, const std::string& sourceName)
{
    Scene scene = parseSceneYaml(text, sourceName);
    framesFromPatterns(scene);
    return scene;
}

bool hasParticles(const Scene& scene) { return !scene.particles.empty(); }

namespace {

/// A source's missing file: at the source's line of the scene file where it
/// has one (a `particles:` entry), else naming the file alone.
[[noreturn]] void missingFile(const Scene& scene, const ParticleSource& source, const std::string& file, int frame)
{
    const std::string what = "frame " + std::to_string(frame) + ": the particle file " + file + " does not exist";
    if (source.sourceLine <= 0) throw InputError(what);
    std::size_t index = 0;
    while (&scene.particles[index] != &source) ++index;
    throw ParseError(scene.source, source.sourceLine, 0, "particles[" + std::to_string(index) + "].file", what);
}

} // namespace

void checkParticleFiles(const Scene& scene, const std::vector<int>& frames)
{
    for (const ParticleSource& source : scene.particles) {
        for (const int frame :
             hasFramePattern(source.file) ? frames : std::vector<int>{frames.empty() ? 0 : frames.front()}) {
            const std::string file =
                hasFramePattern(source.file) ? expandFramePattern(source.file, frame) : source.file;
            std::error_code ec;
            if (!fs::exists(file, ec)) missingFile(scene, source, file, frame);
        }
    }
}

Scene withParticles(const Scene& scene, int frame)
{
    Scene out = scene;
    out.keys = scene.keysOfFrame(frame);
    if (scene.animated()) {
        // A still scene of this frame, its camera kept.
        out.camera = scene.cameraOfFrame(frame);
        out.frames.clear();
    }
    out.particles.clear();
    bool colors = !out.keys.empty();
    for (const ParticleSource& source : scene.particles) {
        const std::string file = hasFramePattern(source.file) ? expandFramePattern(source.file, frame) : source.file;
        std::error_code ec;
        if (!fs::exists(file, ec)) missingFile(scene, source, file, frame);
        Particles particles = readParticles(file);
        if (source.color && particles.colors.empty()) particles.colors.assign(particles.size(), Vec3f(*source.color));
        colors = colors || !particles.colors.empty();
        std::vector<Key> keys = particleKeys(particles, source.settings);
        if (out.keys.empty()) {
            out.keys = std::move(keys); // no second copy of a million keys
        } else {
            out.keys.insert(out.keys.end(), std::make_move_iterator(keys.begin()), std::make_move_iterator(keys.end()));
        }
    }
    out.keyColors = colors;
    return out;
}

} // namespace softvdb
