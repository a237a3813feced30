#include "softvdb/scene/Overrides.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace softvdb {

Scene applyOverrides(Scene scene, const SceneOverrides& o)
{
    if (o.voxelSize) {
        if (!(*o.voxelSize >= kMinVoxelSize && *o.voxelSize <= kMaxVoxelSize)) {
            throw InputError(fmt::format("--voxel-size must be between {:g} and {:g}, got {:g}", kMinVoxelSize,
                                         kMaxVoxelSize, *o.voxelSize));
        }
        scene.voxelSize = *o.voxelSize;
        scene.voxelSizeChosen = true;
    }
    if (o.magic) {
        if (!(*o.magic >= kMinMagic && *o.magic <= kMaxMagic)) {
            throw InputError(
                fmt::format("--magic must be between {:g} and {:g}, got {:g}", kMinMagic, kMaxMagic, *o.magic));
        }
        scene.magic = *o.magic;
        if (scene.contactMagic && *scene.contactMagic != scene.magic) {
            scene.warnings.push_back(
                fmt::format("{} rests on the ground at magic {:g}; at --magic {:g} it will float or sink", scene.source,
                            *scene.contactMagic, scene.magic));
        }
        if (scene.surfaceSizeMagic && *scene.surfaceSizeMagic != scene.magic) {
            scene.warnings.push_back(fmt::format("{} sizes keys by their surfaces at magic {:g}; at --magic {:g} "
                                                 "they keep their reach, and their surfaces change size",
                                                 scene.source, *scene.surfaceSizeMagic, scene.magic));
        }
    }
    if (o.samples) {
        if (*o.samples < 1 || *o.samples > kMaxSamples) {
            throw InputError("--samples must be between 1 and " + std::to_string(kMaxSamples));
        }
        scene.render.samples = *o.samples;
    }
    if (o.resolution) {
        const auto [width, height] = *o.resolution;
        if (width < 1 || height < 1 || width > kMaxResolution || height > kMaxResolution) {
            throw InputError("--resolution must be between 1 and " + std::to_string(kMaxResolution)
                             + " pixels a side, got " + std::to_string(width) + "x" + std::to_string(height));
        }
        // Every camera, the frames' own too, and the size an unspecified
        // camera is framed at.
        scene.camera.width = width;
        scene.camera.height = height;
        for (Frame& frame : scene.frames) {
            if (frame.camera) {
                frame.camera->width = width;
                frame.camera->height = height;
            }
        }
    }
    if (o.passes) scene.render.passes = *o.passes;
    if (o.shutter) {
        const auto [open, close] = *o.shutter;
        if (!(std::isfinite(open) && std::isfinite(close) && open <= close && std::abs(open) <= kMaxShutterFrames
              && std::abs(close) <= kMaxShutterFrames)) {
            throw InputError("--shutter: the shutter must open before it closes, within "
                             + std::to_string(int(kMaxShutterFrames)) + " frames of the frame");
        }
        scene.render.shutter = o.shutter;
    }
    if (o.up) scene.exports.up = *o.up;
    if (o.velocityUnit) scene.exports.velocity = *o.velocityUnit;
    if (std::optional<std::string> note = coarseDefaultVoxelSize(scene)) scene.warnings.push_back(std::move(*note));
    return scene;
}

std::optional<std::string> coarseDefaultVoxelSize(const Scene& scene)
{
    if (scene.voxelSizeChosen) return std::nullopt;
    // The smallest half-extent of a positive key, over every frame: a
    // surface can be no larger than its key's reach.
    double smallest = INFINITY;
    const auto visit = [&](const std::vector<Key>& keys) {
        for (const Key& key : keys) {
            if (key.sign > 0.0) smallest = std::min({smallest, key.axes[0], key.axes[1], key.axes[2]});
        }
    };
    visit(scene.keys);
    for (const Frame& frame : scene.frames) visit(frame.keys);
    // A particle source's keys reach its support radius (their files are
    // not read yet; a source whose radii come from its file is left out).
    for (const ParticleSource& source : scene.particles) {
        if (source.settings.radius)
            smallest = std::min(smallest, *source.settings.radius * source.settings.supportRadii);
    }
    // Below 4 voxels of reach a lone key's surface spans a voxel or two, or
    // falls between the lattice points and is lost.
    if (!(smallest < 4.0 * scene.voxelSize)) return std::nullopt;
    // A suggestion below the lattice's finest is one the reader refuses.
    if (smallest / 8.0 < kMinVoxelSize) {
        return fmt::format("{} sets no voxel_size, and its smallest key reaches only {:.3g}, which even the finest "
                           "voxel size, {:g}, hardly resolves; scale the scene up (its units are free)",
                           scene.source, smallest, kMinVoxelSize);
    }
    return fmt::format("{} sets no voxel_size, and the default {:g} is coarse for its smallest key, which reaches "
                       "{:.3g} ({:.2g} voxels); set voxel_size or --voxel-size, e.g. {:.2g} (softvdb info gives "
                       "the cost)",
                       scene.source, scene.voxelSize, smallest, smallest / scene.voxelSize, smallest / 8.0);
}

} // namespace softvdb
