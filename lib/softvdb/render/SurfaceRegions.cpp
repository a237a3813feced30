#include "softvdb/render/SurfaceRegions.h"

#include "softvdb/core/Memory.h"
#include "softvdb/grid/Lattice.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

namespace softvdb {

namespace {

/// Bytes a region costs all told: the record, its key list, Embree's BVH share.
constexpr double kBytesPerRegion = 256.0;

using Coord = openvdb::Coord;

/// Refines one octree cell; emits the regions it holds in depth-first order.
class Refiner
{
public:
    Refiner(const std::vector<Key>& keys, double magic, double voxelSize, int regionVoxels,
            std::atomic<std::int64_t>& budget)
        : mKeys(keys), mMagic(magic), mH(voxelSize), mRegionVoxels(regionVoxels), mBudget(budget)
    {
    }

    void refine(const Coord& origin, int size, const std::vector<std::uint32_t>& candidates, SurfaceRegions& out)
    {
        const BBoxd box = boxOf(origin, size);
        std::vector<std::uint32_t> reaching;
        reaching.reserve(candidates.size());
        if (!mayHold(box, candidates, &reaching)) return;
        if (size > mRegionVoxels) {
            for (int i = 0; i < 8; ++i) refine(octant(origin, size, i), size / 2, reaching, out);
            return;
        }
        // The box Embree sees is shrunk to the octants that may hold the
        // surface: rays that pass the surface by visit fewer regions. (Going
        // a level further costs more in bounds than it saves in visits.)
        BBoxd tight = box;
        if (size > 1) {
            bool any = false;
            for (int i = 0; i < 8; ++i) {
                const BBoxd sub = boxOf(octant(origin, size, i), size / 2);
                if (!mayHold(sub, reaching)) continue;
                if (any) tight.expand(sub); else tight = sub;
                any = true;
            }
            if (!any) return;
        }
        if (mBudget.fetch_sub(1) <= 0) throw std::length_error("region budget");
        const std::uint32_t first = std::uint32_t(out.keys.size());
        out.keys.insert(out.keys.end(), reaching.begin(), reaching.end());
        out.regions.push_back({tight, first, std::uint32_t(reaching.size())});
    }

    /// Whether the keys' bounds over the box straddle M; collects the keys
    /// that reach the box into `reaching` when given.
    bool mayHold(const BBoxd& box, const std::vector<std::uint32_t>& keys,
                 std::vector<std::uint32_t>* reaching = nullptr) const
    {
        double low = 0.0, high = 0.0;
        for (const std::uint32_t k : keys) {
            const Key::BoxRange range = mKeys[k].rangeOver(box);
            if (!range.reaches) continue;
            if (reaching) reaching->push_back(k);
            low += range.low;
            high += range.high;
        }
        return straddles(low, high);
    }

    /// Origin of octant i (bits x, y, z) of the cell of `size` voxels at `origin`.
    static Coord octant(const Coord& origin, int size, int i)
    {
        const int half = size / 2;
        return origin.offsetBy(i & 1 ? half : 0, i & 2 ? half : 0, i & 4 ? half : 0);
    }

    /// Whether [low, high] holds M, with slack for the rounding of the sums.
    bool straddles(double low, double high) const
    {
        const double slack = 1e-9 * (1.0 + std::abs(mMagic));
        return low - slack <= mMagic && mMagic <= high + slack;
    }

    /// The world box of the cell of `size` voxels at index `origin`: the
    /// voxel centres widened by half a voxel.
    BBoxd boxOf(const Coord& origin, int size) const
    {
        const Vec3d lo = Vec3d(origin.x(), origin.y(), origin.z()) * mH - Vec3d(0.5 * mH);
        return BBoxd(lo, lo + Vec3d(size * mH));
    }

private:
    const std::vector<Key>& mKeys;
    double mMagic, mH;
    int mRegionVoxels;
    std::atomic<std::int64_t>& mBudget;
};

/// Octree root size in voxels: about the median key's extent, so a root cell
/// meets few keys and a key few root cells.
int rootVoxels(const std::vector<Key>& keys, double h, int regionVoxels)
{
    std::vector<double> extents;
    extents.reserve(keys.size());
    for (const Key& key : keys) {
        const Vec3d e = key.worldBounds().extents();
        extents.push_back(std::max({e[0], e[1], e[2]}) / h);
    }
    std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
    int size = regionVoxels;
    while (size < (1 << 20) && 2.0 * size <= extents[extents.size() / 2]) size *= 2;
    return size;
}

void checkMemory(const std::vector<Key>& keys, const RegionSettings& settings, std::int64_t& budget)
{
    const double limit = memoryLimitBytes(settings.maxMemoryBytes);
    budget = std::int64_t(std::min(limit / kBytesPerRegion, 1e18));
    // A first guess from the keys' box faces: a key's surface meets about as
    // many regions as its box's faces do.
    const double region = settings.regionVoxels * settings.voxelSize;
    double estimate = 0.0;
    for (const Key& key : keys) {
        const Vec3d e = key.worldBounds().extents() / region + Vec3d(1.0);
        estimate += 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
    }
    if (estimate > double(budget)) {
        std::ostringstream detail;
        detail.precision(3);
        detail << estimate << " regions of " << region << " units at voxel size " << settings.voxelSize;
        throw memoryLimitError("surface regions", estimate * kBytesPerRegion, limit, detail.str());
    }
}

} // namespace

SurfaceRegions findSurfaceRegions(const std::vector<Key>& keys, double magic, const RegionSettings& settings)
{
    const int regionVoxels = settings.regionVoxels;
    if (regionVoxels < 1 || (regionVoxels & (regionVoxels - 1)) != 0) {
        throw InputError("region size must be a power of two voxels");
    }
    SurfaceRegions result;
    if (keys.empty()) return result;
    const double h = settings.voxelSize;
    std::int64_t budgetCount = 0;
    checkMemory(keys, settings, budgetCount);
    std::atomic<std::int64_t> budget(budgetCount);

    // (root cell, key) for every root cell a key's box, widened by a voxel,
    // reaches; sorted, they group by cell with the keys ascending.
    const int root = rootVoxels(keys, h, regionVoxels);
    std::vector<std::pair<Coord, std::uint32_t>> reach;
    for (std::uint32_t k = 0; k < keys.size(); ++k) {
        openvdb::CoordBBox box = keyIndexBounds(keys[k], h);  // throws beyond OpenVDB's range
        box.expand(1);
        const auto first = [root](int v) { return int(std::floor(double(v) / root)) * root; };
        for (int x = first(box.min().x()); x <= box.max().x(); x += root)
            for (int y = first(box.min().y()); y <= box.max().y(); y += root)
                for (int z = first(box.min().z()); z <= box.max().z(); z += root) reach.emplace_back(Coord(x, y, z), k);
    }
    std::sort(reach.begin(), reach.end());
    struct Cell { Coord origin; std::vector<std::uint32_t> keys; };
    std::vector<Cell> cells;
    for (const auto& [origin, key] : reach) {
        if (cells.empty() || cells.back().origin != origin) cells.push_back({origin, {}});
        cells.back().keys.push_back(key);
    }

    std::vector<SurfaceRegions> perCell(cells.size());
    Refiner refiner(keys, magic, h, regionVoxels, budget);
    try {
        tbb::parallel_for(std::size_t(0), cells.size(), [&](std::size_t i) {
            refiner.refine(cells[i].origin, root, cells[i].keys, perCell[i]);
        });
    } catch (const std::length_error&) {
        // The budget ran out part-way: at least one region more than fits.
        const double limit = memoryLimitBytes(settings.maxMemoryBytes);
        std::ostringstream detail;
        detail.precision(3);
        detail << "more than " << double(budgetCount) << " regions at voxel size " << h;
        throw memoryLimitError("surface regions", limit + kBytesPerRegion, limit, detail.str());
    }

    std::size_t regionCount = 0, keyCount = 0;
    for (const SurfaceRegions& part : perCell) {
        regionCount += part.regions.size();
        keyCount += part.keys.size();
    }
    result.regions.reserve(regionCount);
    result.keys.reserve(keyCount);
    for (SurfaceRegions& part : perCell) {
        const std::uint32_t offset = std::uint32_t(result.keys.size());
        for (SurfaceRegion region : part.regions) {
            region.firstKey += offset;
            result.regions.push_back(region);
        }
        result.keys.insert(result.keys.end(), part.keys.begin(), part.keys.end());
    }
    return result;
}

bool clipRayToBox(const BBoxd& box, const Vec3d& origin, const Vec3d& direction, double tMin, double tMax,
                  double& t0, double& t1)
{
    const Vec3d inverse(1.0 / direction[0], 1.0 / direction[1], 1.0 / direction[2]);
    return clipRayToBoxInverse(box, origin, inverse, tMin, tMax, t0, t1);
}

} // namespace softvdb
