#pragma once
/// @file SurfaceCells.h
/// @brief Where the surface F = M can be, found from interval bounds of the
/// exact field without rasterising: an octree of boxes on the voxel lattice,
/// refined top-down, each bounded by the keys that reach it (Key::rangeOver).
///
/// A cell of `size` voxels at index `origin` holds the voxel centres
/// origin + [0, size)³; its box is those centres widened by half a voxel, so
/// neighbouring cells' boxes tile space. A cell whose bounds [Σ low, Σ high]
/// leave out M cannot hold the surface: it is dropped with all its children,
/// and kept as an interior cell when F > M throughout. What remains at leaf
/// size (a VDB leaf, 8³ voxels, by default) are the surface leaves. The work
/// follows the surface's area, not the keys' volume.

#include "softvdb/core/Defaults.h"
#include "softvdb/core/Math.h"
#include "softvdb/field/Key.h"

#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace softvdb {

struct SurfaceCellSettings
{
    double voxelSize = kDefaultVoxelSize; ///< h, world units (> 0)
    int leafVoxels = 8;                   ///< a surface leaf's edge in voxels: a power of two; 8 is a VDB leaf
    /// Refuse (MemoryLimitError) beyond this many bytes of cell records;
    /// 0 means three quarters of the machine's physical memory.
    double maxMemoryBytes = 0.0;
    /// Bytes each surface leaf will cost its user all told, for the refusal
    /// (the record and what is built on it).
    double bytesPerLeaf = 256.0;
    /// Whether the field will be summed in float, as in a grid: the bounds
    /// then get slack for float rounding of the terms and their sum, so a
    /// cell called inside or outside is so in the grid's values too.
    bool floatSums = false;
    /// Stop with TooManyLeaves past this many surface leaves (a caller that
    /// would rather take a coarser lattice than wait for a fine one).
    double maxLeaves = INFINITY;
};

/// More surface leaves than SurfaceCellSettings::maxLeaves.
struct TooManyLeaves : std::runtime_error
{
    TooManyLeaves()
        : std::runtime_error("more surface leaves than asked for")
    {}
};

/// A leaf-size cell where F = M is possible, with the keys that reach it.
struct SurfaceLeaf
{
    openvdb::Coord origin;  ///< index of its first voxel centre
    std::uint32_t firstKey; ///< its keys are SurfaceCells::keys[firstKey, firstKey + keyCount), ascending
    std::uint32_t keyCount;
};

/// A cell where F > M throughout.
struct InteriorCell
{
    openvdb::Coord origin;
    int size = 0;     ///< voxels along an edge: leafVoxels · 2^k
    double low = 0.0; ///< a lower bound on F in the cell, > M
};

/// A root cell of the octree with the keys whose index box, widened by a
/// voxel, reaches it: a superset of the keys of any box inside it.
struct RootCell
{
    openvdb::Coord origin;
    std::vector<std::uint32_t> keys; ///< ascending
};

struct SurfaceCells
{
    double voxelSize = kDefaultVoxelSize;
    int leafVoxels = 8;
    int rootVoxels = 8;
    std::vector<SurfaceLeaf> leaves;    ///< depth first within each root cell, root cells in order
    std::vector<std::uint32_t> keys;    ///< key indices, per leaf
    std::vector<InteriorCell> interior; ///< in the same order
    std::vector<RootCell> roots;        ///< sorted by origin

    /// The world box of a cell: its voxel centres widened by half a voxel.
    BBoxd box(const openvdb::Coord& origin, int size) const;
    /// The keys that may reach the leaf-aligned cell at `origin` (its root
    /// cell's keys); empty when no key does.
    const std::vector<std::uint32_t>& candidateKeys(const openvdb::Coord& origin) const;
};

/// Inactive tiles of `value` over the cell of `size` voxels (a power of two,
/// ≥ a leaf) at `origin`, as coarse as its size and alignment allow.
void fillCell(openvdb::FloatTree& tree, const openvdb::Coord& origin, int size, float value);

/// Classifies the lattice of voxel size h for the surface F = magic.
/// Multi-threaded; the result is the same at any thread count. Throws
/// InputError for keys beyond OpenVDB's coordinate range and
/// MemoryLimitError when the surface leaves would not fit.
SurfaceCells findSurfaceCells(const std::vector<Key>& keys, double magic, const SurfaceCellSettings& settings);

/// Whether the keys' summed bounds over a world box straddle M, with slack
/// for the rounding of the sums; the keys that reach the box go to `reaching`
/// when it is given.
bool boundsMayHold(const std::vector<Key>& keys, const std::vector<std::uint32_t>& candidates, const BBoxd& box,
                   double magic, std::vector<std::uint32_t>* reaching = nullptr, bool floatSums = false);

} // namespace softvdb
