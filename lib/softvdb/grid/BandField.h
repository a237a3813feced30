#pragma once
/// @file BandField.h
/// @brief The summed field F where the surface F = M can be, and no more: what
/// meshing and the level set read, at the cost of the surface's area instead
/// of the keys' volume.
///
/// The surface leaves of SurfaceCells.h, and every leaf next to one (its 26
/// neighbours), hold F exactly as buildField computes it, bit for bit, so
/// every voxel edge that crosses M has both its ends exact. Where F > M
/// throughout a cell, the grid holds an inactive tile with a value above M
/// (a lower bound of F there); everywhere else the background 0, below M
/// (Magic is > 0). Inside therefore reads as inside, and volumeToMesh finds
/// the same polygons with the same vertex positions as on the full field.
/// A band for a mesh (BandUse::Mesh) also frees, once rasterised, each leaf
/// that no voxel edge crossing M comes within two voxels of: volumeToMesh
/// reads only its side there. One inside M becomes such a tile, one outside
/// the background.

#include "softvdb/core/Progress.h"
#include "softvdb/field/Key.h"
#include "softvdb/grid/SurfaceCells.h"

#include <openvdb/openvdb.h>

#include <cstddef>
#include <vector>

namespace softvdb {

/// What a band field costs, from the cells, before its leaves are allocated.
struct BandEstimate
{
    std::size_t surfaceLeaves = 0; ///< leaves that may hold F = M
    /// Those and their 26 neighbours, at most what is rasterised, from
    /// estimateBand; once the band is built, the count it rasterised.
    std::size_t bandLeaves = 0;
    std::size_t interiorCells = 0; ///< cells inside the surface, held as tiles
    double bytes = 0.0;            ///< the leaves, the tree's internal nodes and the cell records
    double meshBytes = 0.0;        ///< bytes + the mesh and volumeToMesh's work on it
    double levelSetBytes = 0.0;    ///< bytes + the level set and its work
    /// False where the surface cells were too many to classify under the
    /// memory limit: the counts are then 0 and the bytes what was refused.
    bool counted = true;
};

/// What is built on a band, per surface leaf, at most: measured on the
/// bundled scenes (about 50 vertices and faces, and volumeToMesh's flags and
/// indices; about 360 band voxels with their crossings and distances, and
/// the level set's own leaves), with room to spare.
inline constexpr double kMeshBytesPerSurfaceLeaf = 4096.0;
inline constexpr double kLevelSetBytesPerSurfaceLeaf = 12288.0;
/// Each float channel built on the level set's band (`density` one, `Cd`
/// three), per surface leaf: measured as about one band leaf of floats per
/// surface leaf on the bundled scenes, with half as much again to spare.
inline constexpr double kAttributeChannelBytesPerSurfaceLeaf = 1.5 * 8 * 8 * 8 * sizeof(float);

struct BandField
{
    openvdb::FloatGrid::Ptr grid; ///< named "field"; exact in the band leaves
    SurfaceCells cells;           ///< without the leaves' key lists (spent by the rasterisation)
    BandEstimate estimate;
    std::vector<openvdb::Coord> bandLeaves; ///< origins of the rasterised leaves, sorted
};

/// The cells and the cost of the band field of the keys for F = magic. When
/// the cells alone would exceed the memory limit, the estimate is what their
/// refusal needed (a lower bound). Throws InputError for keys beyond
/// OpenVDB's range.
BandEstimate estimateBand(const std::vector<Key>& keys, double magic, double voxelSize, double maxMemoryBytes = 0.0);

/// What a band is for, which decides the memory it is checked against.
enum class BandUse { Field, Mesh, LevelSet };

/// Builds the band field; reports "surface bounds" and "rasterising" to
/// run.progress. Throws MemoryLimitError before allocating leaves when the
/// estimate for `use` exceeds run.maxMemoryBytes: with the surface leaves,
/// then with the neighbours that must be exact, before those are
/// allocated. For a level set, with `attributeChannels` float channels more
/// on its band (density, Cd).
BandField buildBandField(const std::vector<Key>& keys, double magic, double voxelSize, const RunSettings& run = {},
                         BandUse use = BandUse::Field, int attributeChannels = 0);

} // namespace softvdb
