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
#include <optional>
#include <string>
#include <vector>

namespace softvdb {

/// One key's sizes, for the table `info` prints.
struct KeySize
{
    std::size_t index = 0;
    std::string id;
    Shape shape = Shape::Sphere;
    double sign = 1.0;
    Vec3d reach{0.0};                 ///< the key's axes: where its field ends
    std::optional<Vec3d> loneSurface; ///< its surface alone at the magic (Key::loneSurface)
};

/// The keys `info` lists one by one; beyond, it gives their count.
constexpr std::size_t kSummaryKeyRows = 32;

struct SceneSummary
{
    std::size_t keyCount = 0;
    std::array<std::size_t, kShapeCount> shapeCounts{}; ///< indexed by Shape
    std::size_t negativeKeys = 0;
    BBoxd bounds;              ///< union of the keys' world boxes
    RasterEstimate estimate;   ///< the full field (the VDB's `field` grid)
    BandEstimate band;         ///< the band around the surface (meshes, the level set)
    std::vector<KeySize> keys; ///< the first kSummaryKeyRows keys
};

/// Throws InputError for a frame the scene lacks or keys beyond OpenVDB's range.
SceneSummary summarizeFrame(const Scene& scene, int frame);

} // namespace softvdb
