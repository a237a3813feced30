#include "softvdb/scene/Overrides.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <fmt/format.h>

#include <cmath>

namespace softvdb {

Scene applyOverrides(Scene scene, const SceneOverrides& o)
{
    if (o.voxelSize) {
        if (!(*o.voxelSize > 0.0) || !std::isfinite(*o.voxelSize))
            throw InputError("--voxel-size must be finite and > 0");
        scene.voxelSize = *o.voxelSize;
    }
    if (o.magic) {
        if (!(*o.magic > 0.0) || !std::isfinite(*o.magic)) throw InputError("--magic must be finite and > 0");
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
            throw InputError("resolution must be between 1 and " + std::to_string(kMaxResolution) + " pixels a side");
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
    return scene;
}

} // namespace softvdb
