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
    std::size_t surfaceLeaves = 0;   ///< leaves that may hold F = M
    std::size_t bandLeaves = 0;      ///< those and their neighbours: the leaves rasterised
    std::size_t interiorCells = 0;   ///< cells inside the surface, held as tiles
    double bytes = 0.0;              ///< the leaves, the tree's internal nodes and the cell records
};

struct BandField
{
    openvdb::FloatGrid::Ptr grid;    ///< named "field"; exact in the band leaves
    SurfaceCells cells;
    BandEstimate estimate;
    std::vector<openvdb::Coord> bandLeaves;  ///< origins of the rasterised leaves, sorted
};

/// The cells and the cost of the band field of the keys for F = magic.
/// Throws like findSurfaceCells.
BandEstimate estimateBand(const std::vector<Key>& keys, double magic, double voxelSize, double maxMemoryBytes = 0.0);

/// Builds the band field; reports "surface bounds" and "rasterising" to
/// run.progress. Throws MemoryLimitError before allocating leaves when the
/// estimate exceeds run.maxMemoryBytes.
BandField buildBandField(const std::vector<Key>& keys, double magic, double voxelSize, const RunSettings& run = {});

} // namespace softvdb
