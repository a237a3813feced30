#include "softvdb/render/SurfaceRegions.h"

#include "softvdb/grid/SurfaceCells.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <optional>

namespace softvdb {

namespace {
/// Bytes a region costs all told: the record, its key list, Embree's BVH share.
constexpr double kBytesPerRegion = 256.0;
} // namespace

SurfaceRegions findSurfaceRegions(const std::vector<Key>& keys, double magic, const RegionSettings& settings,
                                  double maxRegions)
{
    SurfaceCellSettings cellSettings;
    cellSettings.voxelSize = settings.voxelSize;
    cellSettings.leafVoxels = settings.regionVoxels;
    cellSettings.maxMemoryBytes = settings.maxMemoryBytes;
    cellSettings.bytesPerLeaf = kBytesPerRegion;
    cellSettings.maxLeaves = maxRegions;
    const SurfaceCells cells = findSurfaceCells(keys, magic, cellSettings);

    // The box Embree sees is the leaf's, shrunk to its octants that may hold
    // the surface: rays that pass the surface by visit fewer regions. (Going
    // a level further costs more in bounds than it saves in visits.)
    const int size = settings.regionVoxels;
    std::vector<std::optional<BBoxd>> tight(cells.leaves.size());
    tbb::parallel_for(std::size_t(0), cells.leaves.size(), [&](std::size_t i) {
        const SurfaceLeaf& leaf = cells.leaves[i];
        BBoxd box = cells.box(leaf.origin, size);
        if (size > 1) {
            const std::vector<std::uint32_t> leafKeys(cells.keys.begin() + leaf.firstKey,
                                                      cells.keys.begin() + leaf.firstKey + leaf.keyCount);
            const int half = size / 2;
            bool any = false;
            for (int o = 0; o < 8; ++o) {
                const BBoxd sub =
                    cells.box(leaf.origin.offsetBy(o & 1 ? half : 0, o & 2 ? half : 0, o & 4 ? half : 0), half);
                if (!boundsMayHold(keys, leafKeys, sub, magic)) continue;
                if (any)
                    box.expand(sub);
                else
                    box = sub;
                any = true;
            }
            if (!any) return;
        }
        tight[i] = box;
    });

    SurfaceRegions result;
    result.regions.reserve(cells.leaves.size());
    result.keys.reserve(cells.keys.size());
    for (std::size_t i = 0; i < cells.leaves.size(); ++i) {
        if (!tight[i]) continue;
        const SurfaceLeaf& leaf = cells.leaves[i];
        const std::uint32_t first = std::uint32_t(result.keys.size());
        result.keys.insert(result.keys.end(), cells.keys.begin() + leaf.firstKey,
                           cells.keys.begin() + leaf.firstKey + leaf.keyCount);
        result.regions.push_back({*tight[i], first, leaf.keyCount});
    }
    return result;
}

SurfaceRegions findSurfaceRegionsWithin(const std::vector<Key>& keys, double magic, RegionSettings settings,
                                        double maxRegions)
{
    constexpr int kCoarsest = 1 << 12; // a 4096³ tile of OpenVDB's
    while (settings.regionVoxels < kCoarsest) {
        try {
            return findSurfaceRegions(keys, magic, settings, maxRegions);
        } catch (const TooManyLeaves&) {
            settings.regionVoxels *= 2;
        }
    }
    return findSurfaceRegions(keys, magic, settings);
}

bool clipRayToBox(const BBoxd& box, const Vec3d& origin, const Vec3d& direction, double tMin, double tMax, double& t0,
                  double& t1)
{
    const Vec3d inverse(1.0 / direction[0], 1.0 / direction[1], 1.0 / direction[2]);
    return clipRayToBoxInverse(box, origin, inverse, tMin, tMax, t0, t1);
}

} // namespace softvdb
