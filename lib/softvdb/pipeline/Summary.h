#pragma once
/// @file Summary.h
/// @brief What `softvdb info` reports of a frame, before any work is done.

#include "softvdb/core/Math.h"
#include "softvdb/field/Shape.h"
#include "softvdb/grid/BandField.h"
#include "softvdb/grid/Rasterize.h"
#include "softvdb/scene/Scene.h"

#include <array>
#include <cstddef>

namespace softvdb {

struct SceneSummary
{
    std::size_t keyCount = 0;
    std::array<std::size_t, kShapeCount> shapeCounts{}; ///< indexed by Shape
    std::size_t negativeKeys = 0;
    BBoxd bounds;            ///< union of the keys' world boxes
    RasterEstimate estimate; ///< the full field (the VDB's `field` grid)
    BandEstimate band;       ///< the band around the surface (meshes, the level set)
};

/// Throws InputError for a frame the scene lacks or keys beyond OpenVDB's range.
SceneSummary summarizeFrame(const Scene& scene, int frame);

} // namespace softvdb
