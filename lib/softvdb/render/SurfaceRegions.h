#pragma once
/// @file SurfaceRegions.h
/// @brief The boxes where the surface F = M can lie, each with the keys that
/// reach it: the primitives a ray tracer visits instead of empty space.
///
/// The boxes are the surface leaves of grid/SurfaceCells.h (VDB leaf nodes,
/// 8³ voxels of size h, found from interval bounds without a grid), each
/// shrunk to the bounding box of its octants that pass the same test.

#include "softvdb/core/Defaults.h"
#include "softvdb/core/Math.h"
#include "softvdb/field/Key.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace softvdb {

struct SurfaceRegion
{
    BBoxd bounds;           ///< world units: within its leaf's box
    std::uint32_t firstKey; ///< the keys reaching the box are
    std::uint32_t keyCount; ///< SurfaceRegions::keys[firstKey, firstKey + keyCount), ascending
};

struct SurfaceRegions
{
    std::vector<SurfaceRegion> regions;
    std::vector<std::uint32_t> keys; ///< key indices, per region
};

struct RegionSettings
{
    double voxelSize = kDefaultVoxelSize; ///< h, world units (> 0)
    int regionVoxels = 8;                 ///< a region's edge in voxels: a power of two; 8 is a VDB leaf
    /// Refuse (MemoryLimitError) beyond this many bytes; 0 means three
    /// quarters of the machine's physical memory.
    double maxMemoryBytes = 0.0;
};

/// Every region of edge regionVoxels·h on the voxel lattice where F = magic is
/// possible, with the keys that reach it. Multi-threaded; the result is the
/// same at any thread count. Throws InputError for keys beyond OpenVDB's
/// coordinate range and MemoryLimitError when the regions would not fit.
/// Stopped with TooManyLeaves (grid/SurfaceCells.h) past maxRegions regions.
SurfaceRegions findSurfaceRegions(const std::vector<Key>& keys, double magic, const RegionSettings& settings,
                                  double maxRegions = INFINITY);

/// The regions of findSurfaceRegions, coarsened where a finer lattice would
/// hold more than `maxRegions`: regionVoxels doubles (16 h, 32 h, ...) until
/// they fit, each try stopped as soon as it counts one too many (so a try
/// costs at most maxRegions regions' work). A coarser
/// region's bounds are looser but as valid, so the march in it stays exact;
/// only the work to find the surface changes. Throws as findSurfaceRegions
/// when even the coarsest lattice tried does not fit the memory limit.
SurfaceRegions findSurfaceRegionsWithin(const std::vector<Key>& keys, double magic, RegionSettings settings,
                                        double maxRegions);

/// The parameter interval [t0, t1] where origin + t·direction is inside the
/// box, clipped to [tMin, tMax]; false when empty. Slab test.
bool clipRayToBox(const BBoxd& box, const Vec3d& origin, const Vec3d& direction, double tMin, double tMax, double& t0,
                  double& t1);

/// The same with the direction's componentwise inverse 1 / direction given,
/// for rays clipped against many boxes.
inline bool clipRayToBoxInverse(const BBoxd& box, const Vec3d& origin, const Vec3d& inverse, double tMin, double tMax,
                                double& t0, double& t1)
{
    t0 = tMin;
    t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        if (std::isinf(inverse[a])) {
            // The ray runs along the slab (a direction component of ±0): in
            // it everywhere or nowhere.
            if (origin[a] < box.min()[a] || origin[a] > box.max()[a]) return false;
            continue;
        }
        double near = (box.min()[a] - origin[a]) * inverse[a];
        double far = (box.max()[a] - origin[a]) * inverse[a];
        if (near > far) std::swap(near, far);
        t0 = std::max(t0, near);
        t1 = std::min(t1, far);
        if (t0 > t1) return false;
    }
    return true;
}

} // namespace softvdb
