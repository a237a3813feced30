#pragma once
/// @file Overrides.h
/// @brief What a front end (the command line, a binding, the farm's tasks)
/// overrides of a scene, as one settings value: each field that is set
/// replaces the scene's own, and applyOverrides is the one place that does
/// it, so every front end and every job sees the same scene.

#include "softvdb/scene/RenderPass.h"
#include "softvdb/scene/Scene.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace softvdb {

struct SceneOverrides
{
    std::optional<double> magic;                      ///< M (--magic)
    std::optional<double> voxelSize;                  ///< h, world units (--voxel-size)
    std::optional<int> samples;                       ///< render.samples (--samples)
    std::optional<std::pair<int, int>> resolution;    ///< every camera's width, height (--resolution)
    std::optional<std::vector<RenderPass>> passes;    ///< render.passes (--passes)
    std::optional<std::pair<double, double>> shutter; ///< render.shutter, frames (--shutter)
    std::optional<UpAxis> up;                         ///< export.up (--up)
    std::optional<VelocityUnit> velocityUnit;         ///< export.velocity_unit (--velocity-unit)

    bool any() const { return magic || voxelSize || samples || resolution || passes || shutter || up || velocityUnit; }
};

/// The scene with the overrides applied. Throws InputError, naming the
/// option, for a value out of range (magic or h not finite and > 0, samples
/// outside 1–kMaxSamples, a resolution side outside 1–kMaxResolution, a
/// shutter that closes before it opens). A magic other than the one a crawl
/// was placed at adds a warning to scene.warnings.
/// It also adds coarseDefaultVoxelSize's warning where that has one.
Scene applyOverrides(Scene scene, const SceneOverrides& overrides);

/// A warning where h is the default (nothing chose it) and a positive key
/// reaches less than 4 voxels along one of its axes: its surface would span
/// a voxel or two. It names the smallest reach and a voxel size of an eighth
/// of it. Nothing where h was chosen or is fine.
std::optional<std::string> coarseDefaultVoxelSize(const Scene& scene);

} // namespace softvdb
