#pragma once
/// @file Exports.h
/// @brief One frame of a scene to a file: the VDB grids, the mesh, the EXR.
/// Each writes atomically (a temporary file renamed when whole) and throws
/// InputError, MemoryLimitError or IoError; nothing is left behind on failure.

#include "softvdb/core/Progress.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/grid/MeshStats.h"
#include "softvdb/io/ExrIO.h"
#include "softvdb/render/Render.h"
#include "softvdb/scene/FrameMotion.h"
#include "softvdb/scene/Scene.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace softvdb {

struct MeshExportOptions
{
    /// OpenVDB's adaptivity in [0, 1]: 0 keeps every voxel-sized polygon.
    double adaptivity = 0.0;
    /// Mesh the full field (every key's whole box) instead of the band
    /// around the surface: the same polygons at adaptivity 0, at the cost of
    /// the keys' volume. For comparisons.
    bool fullField = false;
};

struct VdbExportOptions
{
    bool field = true;     ///< the `field` grid: the full, exact summed field
    bool surface = true;   ///< the `surface` grid: the level set of F = M from the exact field
    bool density = false;  ///< the `density` grid: a 0–1 fog of the inside, from the level set
    bool color = false;    ///< the `Cd` grid: the blended key colours over the level set's band
    bool velocity = false; ///< the `v` grid: the field's velocity over the band (animated scenes)
    bool half = false;     ///< store the grids as 16-bit floats
};

/// What a VDB export wrote.
struct VdbStats
{
    std::size_t fieldVoxels = 0;    ///< active voxels of `field`
    std::size_t surfaceVoxels = 0;  ///< active voxels of `surface`, the narrow band
    std::size_t densityVoxels = 0;  ///< active voxels of `density` (tiles counted by their voxels)
    std::size_t colorVoxels = 0;    ///< active voxels of `Cd` (tiles counted by their voxels)
    std::size_t velocityVoxels = 0; ///< active voxels of `v` (tiles counted by their voxels)
    std::vector<std::pair<std::string, std::size_t>>
        grids; ///< each grid written, in the file's order, with its active voxels
    std::uintmax_t fileBytes = 0;
};

/// The summed field of a frame (grid "field").
openvdb::FloatGrid::Ptr buildFrameField(const Scene& scene, int frame, const RunSettings& run = {});

/// The checks exportVdb makes before any work: at least one grid, a frame
/// the scene has, and for `v` each key's partner in the neighbouring frame.
/// Returns the motion `v` needs. Throws InputError.
std::optional<FrameMotion> checkVdbExport(const Scene& scene, int frame, const VdbExportOptions& options);

/// The checks exportMesh makes before any work: the adaptivity, the file
/// format, float precision at the keys' distance from the origin.
void checkMeshExport(const Scene& scene, int frame, const std::string& path, const MeshExportOptions& options);

/// Writes the `field`, `surface`, `density`, `Cd` and `v` grids of a frame
/// (those `options` ask for, at least one) with metadata, turned to the
/// scene's export up axis and with v in its velocity unit (scene.exports).
VdbStats exportVdb(const Scene& scene, int frame, const std::string& path, const VdbExportOptions& options = {},
                   const RunSettings& run = {});

/// The surface mesh of a frame, as exportMesh writes it: from the band (or
/// the full field), with analytic normals, colours and, where the keys can
/// be followed to the neighbouring frame, velocities; in the scene's export
/// up axis and velocity unit (scene.exports).
Mesh meshFrame(const Scene& scene, int frame, const MeshExportOptions& options = {}, const RunSettings& run = {});

/// Writes the surface mesh of a frame (.obj or .ply) and returns its statistics.
MeshStats exportMesh(const Scene& scene, int frame, const std::string& path, const MeshExportOptions& options = {},
                     const RunSettings& run = {});

/// The image's world-space data, N and P, in the export frame of `up`
/// (the camera's matrices turn as writeExr writes them, by ExrSettings::up).
void turnImage(Image& image, UpAxis up);

/// Renders a frame and writes it as an OpenEXR file, its world-space data
/// (N, P, the camera's matrices) in the scene's export up axis; that axis
/// replaces exr.up.
RenderResult renderFrameToExr(const Scene& scene, int frame, const std::string& path, const RenderOptions& options = {},
                              const ExrSettings& exr = {}, const RunSettings& run = {});

} // namespace softvdb
