#pragma once
/// @file Rasterize.h
/// @brief Keys → per-key sparse grids → the summed field F (docs/model.md §5).
///
/// Voxel (i, j, k) has its centre at h·(i, j, k) and holds F evaluated exactly
/// there: each key's term in double, rounded to float, the terms summed in
/// float in key order, as OpenVDB's SumMergeOp sums per-key grids. Each key
/// visits only the voxel centres inside its world-space box (clipped along
/// each row to its support); each leaf is summed on its own, in parallel, so
/// the result is bit-identical at any thread count.

#include "softvdb/core/Defaults.h"
#include "softvdb/core/Memory.h"
#include "softvdb/core/Progress.h"
#include "softvdb/field/Key.h"
#include "softvdb/field/KeyEvaluator.h"
#include "softvdb/grid/Lattice.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace softvdb {

/// What rasterising a list of keys will cost, worked out before anything is allocated.
struct RasterEstimate
{
    double keyVoxels = 0.0;        ///< voxel centres visited, Σ over keys (each key's index box)
    double largestKeyVoxels = 0.0; ///< the most any one key visits
    std::size_t largestKey = 0;    ///< its index in the key list
    double leafTouches = 0.0;      ///< (leaf, key) pairs: Σ over keys of the leaves their box touches
    double fieldBytes = 0.0;       ///< upper bound on the memory the summed field and the
                                   ///< per-key grids in flight take, leaves and internal
                                   ///< nodes, in bytes
};

struct RasterSettings
{
    double voxelSize = kDefaultVoxelSize; ///< h, world units (> 0)
    /// Refuse (MemoryLimitError) when the estimate exceeds this many bytes;
    /// 0 means three quarters of the machine's physical memory.
    double maxMemoryBytes = 0.0;
    /// Called after each batch of keys, from the calling thread.
    std::function<void(std::size_t keysDone, std::size_t keysTotal)> progress;
};

/// Cost of rasterising the keys; throws like keyIndexBounds.
RasterEstimate estimateRaster(const std::vector<Key>& keys, double voxelSize);

/// One key's terms s·w·f over the voxels of the leaf at `origin` that lie in
/// `box` (the key's index box), each rounded to float, into `values` (512,
/// in the leaf's offset order) with their bits set in `active`; voxels where
/// f = 0 are left as they are. False when the key contributes nothing there.
bool fillKeyValues(const KeyEvaluator& key, double voxelSize, const openvdb::Coord& origin,
                   const openvdb::CoordBBox& box, float* values, openvdb::util::NodeMask<3>& active);

/// One key's terms s·w·f over the voxels of the leaf at `origin` that lie in
/// `box` (the key's index box), each rounded to float; voxels where f = 0 stay
/// inactive at 0. Visits along each row only the voxels in the key's support.
/// Nothing when the key contributes nothing there.
std::unique_ptr<openvdb::FloatTree::LeafNodeType> fillKeyLeaf(const KeyEvaluator& key, double voxelSize,
                                                              const openvdb::Coord& origin,
                                                              const openvdb::CoordBBox& box);

/// F over the leaf at `origin`: each key's terms (fillKeyValues) summed in
/// key order exactly as OpenVDB's SumMergeOp sums per-key grids (the first
/// key's leaf of terms as it is, zeros included, every later one added voxel
/// by voxel), so any set of leaves built this way equals the full field's to
/// the bit. `keys` (ascending) must hold every key with a term in the leaf;
/// `boxes` are their index boxes. Nothing when no key contributes.
std::unique_ptr<openvdb::FloatTree::LeafNodeType> sumKeyLeaves(const openvdb::Coord& origin, const std::uint32_t* keys,
                                                               std::size_t count,
                                                               const std::vector<KeyEvaluator>& evaluators,
                                                               const std::vector<openvdb::CoordBBox>& boxes,
                                                               double voxelSize);

/// One key's contribution s·w·f as a sparse grid (background 0; voxels where
/// f = 0 stay inactive). Multi-threaded over the key's leaf nodes.
openvdb::FloatGrid::Ptr rasterizeKey(const Key& key, double voxelSize);

/// The summed field F of the keys: grid named "field", fog-volume class,
/// background 0. Throws MemoryLimitError before allocating when the estimate
/// exceeds settings.maxMemoryBytes.
openvdb::FloatGrid::Ptr buildField(const std::vector<Key>& keys, const RasterSettings& settings);

/// The same, reporting the stage "rasterising" to run.progress.
openvdb::FloatGrid::Ptr buildField(const std::vector<Key>& keys, double voxelSize, const RunSettings& run);

} // namespace softvdb
