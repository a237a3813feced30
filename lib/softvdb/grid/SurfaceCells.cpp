#include "softvdb/grid/SurfaceCells.h"

#include "softvdb/core/Memory.h"
#include "softvdb/grid/Lattice.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softvdb {

namespace {

using openvdb::Coord;

/// The summed bounds of the keys over a box: [Σ low, Σ high], with the slack
/// their rounding needs.
struct Bounds
{
    double low = 0.0, high = 0.0;
    double scale = 0.0; // Σ max(|low|, |high|): the size of the terms
    std::size_t terms = 0;

    /// Slack for the double sums of the bounds, and with floatSums for a
    /// float sum of float terms: each rounding is at most 2⁻²⁴ of the partial
    /// sum, and there are terms + 1 of them.
    double slack(double magic, bool floatSums) const
    {
        const double doubles = 1e-9 * (1.0 + std::abs(magic));
        return floatSums ? doubles + 0x1p-23 * double(terms + 1) * scale : doubles;
    }
};

Bounds sumBounds(const std::vector<Key>& keys, const std::vector<std::uint32_t>& candidates, const BBoxd& box,
                 std::vector<std::uint32_t>* reaching)
{
    Bounds sum;
    for (const std::uint32_t k : candidates) {
        const Key::BoxRange range = keys[k].rangeOver(box);
        if (!range.reaches) continue;
        if (reaching) reaching->push_back(k);
        sum.low += range.low;
        sum.high += range.high;
        sum.scale += std::max(std::abs(range.low), std::abs(range.high));
        ++sum.terms;
    }
    return sum;
}

/// One root cell's octree, refined depth first.
class Refiner
{
public:
    Refiner(const std::vector<Key>& keys, double magic, const SurfaceCellSettings& settings, const SurfaceCells& cells,
            std::atomic<std::int64_t>& budget, std::atomic<std::int64_t>& leavesLeft)
        : mKeys(keys)
        , mMagic(magic)
        , mFloatSums(settings.floatSums)
        , mBytesPerLeaf(std::int64_t(settings.bytesPerLeaf))
        , mCells(cells)
        , mBudget(budget)
        , mLeavesLeft(leavesLeft)
    {}

    struct Output
    {
        std::vector<SurfaceLeaf> leaves;
        std::vector<std::uint32_t> keys;
        std::vector<InteriorCell> interior;
    };

    void refine(const Coord& origin, int size, const std::vector<std::uint32_t>& candidates, Output& out)
    {
        const BBoxd box = mCells.box(origin, size);
        std::vector<std::uint32_t> reaching;
        reaching.reserve(candidates.size());
        const Bounds bounds = sumBounds(mKeys, candidates, box, &reaching);
        const double slack = bounds.slack(mMagic, mFloatSums);
        if (bounds.low - slack > mMagic) {
            out.interior.push_back({origin, size, bounds.low - slack});
            return;
        }
        if (!(bounds.high + slack >= mMagic)) return; // F < M throughout
        if (size > mCells.leafVoxels) {
            const int half = size / 2;
            for (int i = 0; i < 8; ++i) {
                refine(origin.offsetBy(i & 1 ? half : 0, i & 2 ? half : 0, i & 4 ? half : 0), half, reaching, out);
            }
            return;
        }
        // The leaf's cost and its key list's, twice (here and in the
        // merged cells): where thousands of keys overlap, the lists are
        // most of the memory.
        const std::int64_t cost = mBytesPerLeaf + std::int64_t(2 * sizeof(std::uint32_t) * reaching.size());
        if (mBudget.fetch_sub(cost) < cost) throw std::length_error("cell budget");
        if (mLeavesLeft.fetch_sub(1) < 1) throw TooManyLeaves();
        out.leaves.push_back({origin, std::uint32_t(out.keys.size()), std::uint32_t(reaching.size())});
        out.keys.insert(out.keys.end(), reaching.begin(), reaching.end());
    }

private:
    const std::vector<Key>& mKeys;
    double mMagic;
    bool mFloatSums;
    std::int64_t mBytesPerLeaf;
    const SurfaceCells& mCells;
    std::atomic<std::int64_t>& mBudget;
    std::atomic<std::int64_t>& mLeavesLeft;
};

/// Octree root size in voxels: about the median key's extent, so a root cell
/// meets few keys and a key few root cells.
int rootVoxelsOf(const std::vector<Key>& keys, double h, int leafVoxels)
{
    std::vector<double> extents;
    extents.reserve(keys.size());
    for (const Key& key : keys) {
        const Vec3d e = key.worldBounds().extents();
        extents.push_back(std::max({e[0], e[1], e[2]}) / h);
    }
    std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
    int size = leafVoxels;
    while (size < (1 << 20) && 2.0 * size <= extents[extents.size() / 2]) size *= 2;
    return size;
}

/// A first guess from the keys' box faces, before any work: a key's surface
/// meets about as many leaves as its box's faces do. Returns the budget in
/// bytes that the refinement spends leaf by leaf.
std::int64_t leafBudget(const std::vector<Key>& keys, const SurfaceCellSettings& settings)
{
    const double limit = memoryLimitBytes(settings.maxMemoryBytes);
    const double budget = std::min(limit / settings.bytesPerLeaf, 1e18);
    const double leaf = settings.leafVoxels * settings.voxelSize;
    double estimate = 0.0;
    for (const Key& key : keys) {
        const Vec3d e = key.worldBounds().extents() / leaf + Vec3d(1.0);
        estimate += 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
    }
    if (estimate > budget) {
        // Many small keys that overlap (a fluid's particles) count the same
        // leaves over and over, and even the leaves their boxes cover bound
        // the fluid's volume, not its surface (a 10 M particle frame covers
        // three times the leaves its surface meets). No refusal on a guess
        // then: the refinement counts the real leaves against the same
        // budget and stops at the first one too many. A key wider than 4³
        // cells of 4³ leaves keeps the guess.
        const double coarse = 4.0 * leaf;
        const bool allSmall = std::all_of(keys.begin(), keys.end(), [&](const Key& key) {
            const BBoxd b = key.worldBounds();
            double span = 1.0; // in doubles: a huge key's cell counts overflow 64 bits
            for (int a = 0; a < 3; ++a) {
                span *= std::floor(b.max()[a] / coarse) - std::floor(b.min()[a] / coarse) + 1.0;
            }
            return span <= 64.0;
        });
        if (allSmall) return std::int64_t(std::min(limit, 1e18));
    }
    if (estimate > budget) {
        std::ostringstream detail;
        detail.precision(3);
        detail << estimate << " regions of " << leaf << " units at voxel size " << settings.voxelSize;
        throw memoryLimitError("surface regions", estimate * settings.bytesPerLeaf, limit, detail.str());
    }
    return std::int64_t(std::min(limit, 1e18));
}

/// The root cells a key's box, widened by a voxel, reaches, each with its
/// keys ascending, sorted by origin. A fluid's million particles reach tens
/// of millions of (cell, key) pairs: where the cells' span is small next to
/// that, they are counted into a dense grid of cells (two passes, in key
/// order) rather than sorted; the result is the same either way.
std::vector<RootCell> rootCells(const std::vector<Key>& keys, double h, int root, double limit)
{
    const auto cellOf = [root](int v) { return int(std::floor(double(v) / root)); };
    std::vector<openvdb::CoordBBox> spans(keys.size()); // in root cells
    openvdb::CoordBBox all;
    double pairs = 0.0;
    for (std::uint32_t k = 0; k < keys.size(); ++k) {
        openvdb::CoordBBox box = keyIndexBounds(keys[k], h); // throws beyond OpenVDB's range
        box.expand(1);
        if (box.empty()) continue;
        spans[k] = openvdb::CoordBBox(Coord(cellOf(box.min().x()), cellOf(box.min().y()), cellOf(box.min().z())),
                                      Coord(cellOf(box.max().x()), cellOf(box.max().y()), cellOf(box.max().z())));
        all.expand(spans[k]);
        pairs += double(spans[k].volume());
    }
    const auto forCells = [&](const openvdb::CoordBBox& span, auto&& each) {
        for (int x = span.min().x(); x <= span.max().x(); ++x)
            for (int y = span.min().y(); y <= span.max().y(); ++y)
                for (int z = span.min().z(); z <= span.max().z(); ++z) each(x, y, z);
    };
    std::vector<RootCell> roots;
    if (all.empty()) return roots;
    const double dense = double(all.dim().x()) * double(all.dim().y()) * double(all.dim().z());
    const bool counted = dense <= std::max(4.0 * pairs, 1e6) && dense <= 1e8;
    // The lists before they are made: long, thin keys reach many cells each.
    const double listBytes = counted ? pairs * sizeof(std::uint32_t) + dense * 2 * sizeof(std::uint32_t)
                                     : pairs * (sizeof(std::pair<Coord, std::uint32_t>) + sizeof(std::uint32_t));
    if (listBytes > limit) {
        std::ostringstream detail;
        detail.precision(3);
        detail << pairs << " (cell, key) pairs at voxel size " << h;
        throw memoryLimitError("surface regions", listBytes, limit, detail.str());
    }
    if (counted) {
        // x-major cell indices run in Coord's (x, y, z) order.
        const std::int64_t dy = all.dim().y(), dz = all.dim().z();
        const auto indexOf = [&](int x, int y, int z) {
            return ((std::int64_t(x - all.min().x()) * dy) + (y - all.min().y())) * dz + (z - all.min().z());
        };
        std::vector<std::uint32_t> counts(std::size_t(dense), 0);
        for (const openvdb::CoordBBox& span : spans)
            forCells(span, [&](int x, int y, int z) { ++counts[std::size_t(indexOf(x, y, z))]; });
        std::vector<std::uint32_t> slot(counts.size(), 0); // a cell's place in roots
        for (std::size_t c = 0; c < counts.size(); ++c) {
            if (counts[c] == 0) continue;
            slot[c] = std::uint32_t(roots.size());
            const std::int64_t x = std::int64_t(c) / (dy * dz), y = (std::int64_t(c) / dz) % dy,
                               z = std::int64_t(c) % dz;
            roots.push_back(
                {Coord(int(x + all.min().x()) * root, int(y + all.min().y()) * root, int(z + all.min().z()) * root),
                 {}});
            roots.back().keys.reserve(counts[c]);
        }
        for (std::uint32_t k = 0; k < keys.size(); ++k)
            forCells(spans[k],
                     [&](int x, int y, int z) { roots[slot[std::size_t(indexOf(x, y, z))]].keys.push_back(k); });
        return roots;
    }
    // (root cell, key) pairs, sorted: they group by cell with the keys ascending.
    std::vector<std::pair<Coord, std::uint32_t>> reach;
    for (std::uint32_t k = 0; k < keys.size(); ++k)
        forCells(spans[k], [&](int x, int y, int z) { reach.emplace_back(Coord(x * root, y * root, z * root), k); });
    tbb::parallel_sort(reach.begin(), reach.end()); // distinct pairs: one order, whoever sorts
    for (const auto& [origin, key] : reach) {
        if (roots.empty() || roots.back().origin != origin) roots.push_back({origin, {}});
        roots.back().keys.push_back(key);
    }
    return roots;
}

} // namespace

void fillCell(openvdb::FloatTree& tree, const Coord& origin, int size, float value)
{
    // OpenVDB's tile levels: 1 is a leaf's 8³, 2 is 128³, 3 is 4096³.
    int level = 1, edge = kLeafDim;
    if (size >= 4096) {
        level = 3;
        edge = 4096;
    } else if (size >= 128) {
        level = 2;
        edge = 128;
    }
    for (int x = 0; x < size; x += edge)
        for (int y = 0; y < size; y += edge)
            for (int z = 0; z < size; z += edge) tree.addTile(level, origin.offsetBy(x, y, z), value, false);
}

BBoxd SurfaceCells::box(const Coord& origin, int size) const
{
    const Vec3d lo = Vec3d(origin.x(), origin.y(), origin.z()) * voxelSize - Vec3d(0.5 * voxelSize);
    return BBoxd(lo, lo + Vec3d(size * voxelSize));
}

const std::vector<std::uint32_t>& SurfaceCells::candidateKeys(const Coord& origin) const
{
    static const std::vector<std::uint32_t> kNone;
    const auto floorTo = [this](int v) { return int(std::floor(double(v) / rootVoxels)) * rootVoxels; };
    const Coord root(floorTo(origin.x()), floorTo(origin.y()), floorTo(origin.z()));
    const auto it = std::lower_bound(roots.begin(), roots.end(), root,
                                     [](const RootCell& cell, const Coord& c) { return cell.origin < c; });
    return it != roots.end() && it->origin == root ? it->keys : kNone;
}

bool boundsMayHold(const std::vector<Key>& keys, const std::vector<std::uint32_t>& candidates, const BBoxd& box,
                   double magic, std::vector<std::uint32_t>* reaching, bool floatSums)
{
    const Bounds bounds = sumBounds(keys, candidates, box, reaching);
    const double slack = bounds.slack(magic, floatSums);
    return bounds.low - slack <= magic && magic <= bounds.high + slack;
}

SurfaceCells findSurfaceCells(const std::vector<Key>& keys, double magic, const SurfaceCellSettings& settings)
{
    const int leafVoxels = settings.leafVoxels;
    if (leafVoxels < 1 || (leafVoxels & (leafVoxels - 1)) != 0) {
        throw InputError("region size must be a power of two voxels");
    }
    SurfaceCells cells;
    cells.voxelSize = settings.voxelSize;
    cells.leafVoxels = leafVoxels;
    if (keys.empty()) return cells;
    const double h = settings.voxelSize;
    const std::int64_t budgetBytes = leafBudget(keys, settings);
    std::atomic<std::int64_t> budget(budgetBytes);

    const int root = rootVoxelsOf(keys, h, leafVoxels);
    cells.rootVoxels = root;
    cells.roots = rootCells(keys, h, root, memoryLimitBytes(settings.maxMemoryBytes));

    std::vector<Refiner::Output> perRoot(cells.roots.size());
    std::atomic<std::int64_t> leavesLeft(std::int64_t(std::min(settings.maxLeaves, 9e18)));
    Refiner refiner(keys, magic, settings, cells, budget, leavesLeft);
    try {
        tbb::parallel_for(std::size_t(0), cells.roots.size(), [&](std::size_t i) {
            refiner.refine(cells.roots[i].origin, root, cells.roots[i].keys, perRoot[i]);
        });
    } catch (const std::length_error&) {
        // The budget ran out part-way: at least one leaf more than fits.
        const double limit = memoryLimitBytes(settings.maxMemoryBytes);
        std::ostringstream detail;
        detail.precision(3);
        detail << "regions of " << leafVoxels << "³ voxels and their key lists at voxel size " << h;
        throw memoryLimitError("surface regions", limit + settings.bytesPerLeaf, limit, detail.str());
    }

    std::size_t leafCount = 0, keyCount = 0, interiorCount = 0;
    for (const Refiner::Output& part : perRoot) {
        leafCount += part.leaves.size();
        keyCount += part.keys.size();
        interiorCount += part.interior.size();
    }
    cells.leaves.reserve(leafCount);
    cells.keys.reserve(keyCount);
    cells.interior.reserve(interiorCount);
    for (Refiner::Output& part : perRoot) {
        const std::uint32_t offset = std::uint32_t(cells.keys.size());
        for (SurfaceLeaf leaf : part.leaves) {
            leaf.firstKey += offset;
            cells.leaves.push_back(leaf);
        }
        cells.keys.insert(cells.keys.end(), part.keys.begin(), part.keys.end());
        cells.interior.insert(cells.interior.end(), part.interior.begin(), part.interior.end());
    }
    return cells;
}

} // namespace softvdb
