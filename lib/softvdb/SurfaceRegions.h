#pragma once
/// @file SurfaceRegions.h
/// @brief The boxes where the surface F = M can lie, each with a bound on
/// |∇F| inside it: the primitives a ray tracer visits instead of empty space.
///
/// One box per VDB leaf node (8³ voxels) that some key's box reaches: the
/// leaf's voxel centres widened by half a voxel, so every point of the box is
/// within h√3/2 of a sampled centre. With L = Σ (gradient bounds of the keys
/// reaching the leaf), F anywhere in the box lies within L·h√3/2 of some
/// sample, so a leaf whose samples all sit further than that from M cannot
/// hold the surface and is dropped.

#include "softvdb/Key.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <vector>

namespace softvdb {

struct SurfaceRegion
{
    BBoxd bounds;              ///< world units
    double gradientBound;      ///< bound on |∇F| in the box, 1 / world units; may be +inf
    std::uint32_t firstKey;    ///< the keys reaching the box are
    std::uint32_t keyCount;    ///< SurfaceRegions::keys[firstKey, firstKey + keyCount), ascending
};

struct SurfaceRegions
{
    std::vector<SurfaceRegion> regions;
    std::vector<std::uint32_t> keys;  ///< key indices, per region
};

/// Regions of the field grid (as built by buildField from the same keys at
/// its voxel size) that may hold F = magic. Multi-threaded; deterministic order.
SurfaceRegions findSurfaceRegions(const openvdb::FloatGrid& field, const std::vector<Key>& keys, double magic);

/// The parameter interval [t0, t1] where origin + t·direction is inside the
/// box, clipped to [tMin, tMax]; false when empty. Slab test.
bool clipRayToBox(const BBoxd& box, const Vec3d& origin, const Vec3d& direction, double tMin, double tMax,
                  double& t0, double& t1);

} // namespace softvdb
