#pragma once
/// @file Pipeline.h
/// @brief The jobs behind the command line, one frame at a time: describe a
/// scene, export the field and surface as VDB, export the surface as a mesh.

#include "softvdb/Mesh.h"
#include "softvdb/Rasterize.h"
#include "softvdb/Scene.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace softvdb {

/// Reports progress of long work: a stage name and the fraction done in [0, 1].
using ProgressFn = std::function<void(const std::string& stage, double fraction)>;

struct PipelineSettings
{
    double maxMemoryBytes = 0.0;  ///< see RasterSettings::maxMemoryBytes
    double adaptivity = 0.0;      ///< mesh export only, see MeshSettings
    ProgressFn progress;          ///< may be empty
};

/// The frames to process: `frame` alone, the inclusive `range`, or every frame
/// of the scene (a still scene has the single frame 0). Throws InputError for
/// frames the scene lacks or an empty range.
std::vector<int> selectFrames(const Scene& scene, std::optional<int> frame,
                              std::optional<std::pair<int, int>> range);

/// What `softvdb info` prints for a frame.
struct SceneSummary
{
    std::size_t keyCount = 0;
    std::size_t shapeCounts[4] = {0, 0, 0, 0};  ///< by Shape
    std::size_t negativeKeys = 0;
    BBoxd bounds;                               ///< union of the keys' world boxes
    RasterEstimate estimate;
};

SceneSummary summarizeFrame(const Scene& scene, int frame);

/// The summed field of a frame (grid "field").
openvdb::FloatGrid::Ptr buildFrameField(const Scene& scene, int frame, const PipelineSettings& settings);

/// Writes `field` and `surface` grids of a frame with metadata; returns the
/// surface mesh's statistics (the level set is built from that mesh).
MeshStats exportVdb(const Scene& scene, int frame, const std::string& path, const PipelineSettings& settings);

/// Writes the surface mesh of a frame (.obj or .ply) and returns its statistics.
MeshStats exportMesh(const Scene& scene, int frame, const std::string& path, const PipelineSettings& settings);

} // namespace softvdb
