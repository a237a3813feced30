#include "softvdb/grid/Rasterize.h"

#include "softvdb/field/KeyEvaluator.h"

#include <openvdb/tools/Merge.h>
#include <openvdb/tree/NodeManager.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <unordered_set>

namespace softvdb {

namespace {

using openvdb::Coord;
using openvdb::CoordBBox;
using FloatTree = openvdb::FloatTree;
using FloatLeaf = FloatTree::LeafNodeType;

// Keys are rasterised in batches (batchesOf).
constexpr std::uint64_t kBatchVoxels = 64ull << 20;
constexpr std::size_t kBatchKeys = 64;

std::string keyLabel(const Key& key, std::size_t index)
{
    std::string label = "key " + std::to_string(index);
    if (key.sourceLine > 0) label += " (line " + std::to_string(key.sourceLine) + ")";
    return label;
}

} // namespace

bool fillKeyValues(const KeyEvaluator& key, double voxelSize, const openvdb::Coord& origin,
                   const openvdb::CoordBBox& box, float* values, openvdb::util::NodeMask<3>& active)
{
    const CoordBBox leafBox = CoordBBox::createCube(origin, kLeafDim);
    CoordBBox span = leafBox;
    span.intersect(box);
    if (span.empty()) return false;

    // Gauge coordinates are affine in the index: t(k) = t(k0) + (k - k0)·dt.
    const Vec3d dt = key.gaugeStep(Vec3d(0.0, 0.0, voxelSize));
    const double weight = key.signedWeight();
    bool any = false;
    for (int i = span.min().x(); i <= span.max().x(); ++i) {
        for (int j = span.min().y(); j <= span.max().y(); ++j) {
            const int k0 = span.min().z();
            const Vec3d t0 = key.gaugeCoordinates(Vec3d(i, j, k0) * voxelSize);
            double m0, m1;
            if (!key.supportInterval(t0, dt, m0, m1)) continue;
            // Widened by a hair so rounding in the interval cannot drop a
            // voxel whose value is not exactly 0; valueAt rejects the rest.
            m0 -= 1e-9;
            m1 += 1e-9;
            const int first = std::max(k0, k0 + int(std::ceil(std::clamp(m0, -1.0, double(kLeafDim)))));
            const int last = std::min(span.max().z(), k0 + int(std::floor(std::clamp(m1, -1.0, double(kLeafDim)))));
            for (int k = first; k <= last; ++k) {
                const double f = key.valueAt(t0 + dt * double(k - k0));
                if (f == 0.0) continue;
                const openvdb::Index n = FloatLeaf::coordToOffset(Coord(i, j, k));
                values[n] = float(weight * f);
                active.setOn(n);
                any = true;
            }
        }
    }
    return any;
}

std::unique_ptr<openvdb::FloatTree::LeafNodeType> fillKeyLeaf(const KeyEvaluator& key, double voxelSize,
                                                            const openvdb::Coord& origin, const openvdb::CoordBBox& box)
{
    auto leaf = std::make_unique<FloatLeaf>(origin, 0.0f, false);
    if (!fillKeyValues(key, voxelSize, origin, box, leaf->buffer().data(), leaf->getValueMask())) return nullptr;
    return leaf;
}

/// Consecutive keys rasterised together: up to kBatchVoxels voxel visits
/// and kBatchKeys keys, so the per-key grids in flight stay small next to the
/// summed field (each grid has internal nodes of its own, 300 KB even for a
/// key of one voxel). A key that alone exceeds the visits is a batch of its own.
std::vector<std::pair<std::size_t, std::size_t>> batchesOf(const std::vector<Key>& keys, double voxelSize)
{
    std::vector<std::pair<std::size_t, std::size_t>> batches;
    std::size_t begin = 0;
    while (begin < keys.size()) {
        std::size_t end = begin;
        double batchVoxels = 0.0;
        while (end < keys.size() && end - begin < kBatchKeys) {
            const double voxels = voxelCount(keyIndexBounds(keys[end], voxelSize));
            if (end > begin && batchVoxels + voxels > double(kBatchVoxels)) break;
            batchVoxels += voxels;
            ++end;
        }
        batches.emplace_back(begin, end);
        begin = end;
    }
    return batches;
}

RasterEstimate estimateRaster(const std::vector<Key>& keys, double voxelSize)
{
    RasterEstimate estimate;
    std::vector<double> keyBytes(keys.size());
    double leaves = 0.0, level1 = 0.0, level2 = 0.0;
    // The summed field shares internal nodes between keys: count each one
    // once where a key touches few (the many-small-keys case), and a big
    // key's by its box.
    constexpr double kFewNodes = 64.0;
    std::unordered_set<std::uint64_t> level1Seen, level2Seen;
    const auto blockId = [](const Coord& c, int log2Edge) {
        return (std::uint64_t(std::uint32_t(c.x() >> log2Edge) & 0x1fffff) << 42)
               | (std::uint64_t(std::uint32_t(c.y() >> log2Edge) & 0x1fffff) << 21)
               | std::uint64_t(std::uint32_t(c.z() >> log2Edge) & 0x1fffff);
    };
    const auto countNodes = [&](const CoordBBox& box, int log2Edge, std::unordered_set<std::uint64_t>& seen) {
        const double count = nodeCount(box, log2Edge);
        if (count > kFewNodes) return count;
        const int edge = 1 << log2Edge;
        const auto lo = [&](int v) { return v & ~(edge - 1); };
        for (int x = lo(box.min().x()); x <= box.max().x(); x += edge)
            for (int y = lo(box.min().y()); y <= box.max().y(); y += edge)
                for (int z = lo(box.min().z()); z <= box.max().z(); z += edge) seen.insert(blockId(Coord(x, y, z), log2Edge));
        return 0.0;
    };
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const CoordBBox box = keyIndexBounds(keys[i], voxelSize);
        const double voxels = voxelCount(box);
        estimate.keyVoxels += voxels;
        if (voxels > estimate.largestKeyVoxels || i == 0) {
            estimate.largestKeyVoxels = voxels;
            estimate.largestKey = i;
        }
        keyBytes[i] = treeBytes(box);
        if (box.empty()) continue;
        leaves += leafCount(box);
        level1 += countNodes(box, 7, level1Seen);
        level2 += countNodes(box, 12, level2Seen);
    }
    level1 += double(level1Seen.size());
    level2 += double(level2Seen.size());
    // The grids in flight: the largest batch.
    double inFlight = 0.0;
    for (const auto& [begin, end] : batchesOf(keys, voxelSize)) {
        double batch = 0.0;
        for (std::size_t i = begin; i < end; ++i) batch += keyBytes[i];
        inFlight = std::max(inFlight, batch);
    }
    estimate.fieldBytes = leaves * kLeafBytes + level1 * kLevel1NodeBytes + level2 * kLevel2NodeBytes + inFlight;
    return estimate;
}

openvdb::FloatGrid::Ptr rasterizeKey(const Key& key, double voxelSize)
{
    const CoordBBox box = keyIndexBounds(key, voxelSize);
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(voxelTransform(voxelSize));
    if (box.empty()) return grid;

    std::vector<Coord> origins;
    origins.reserve(leafCount(box));
    const Coord first(box.min().x() & ~(kLeafDim - 1), box.min().y() & ~(kLeafDim - 1),
                      box.min().z() & ~(kLeafDim - 1));
    for (int x = first.x(); x <= box.max().x(); x += kLeafDim) {
        for (int y = first.y(); y <= box.max().y(); y += kLeafDim) {
            for (int z = first.z(); z <= box.max().z(); z += kLeafDim) origins.emplace_back(x, y, z);
        }
    }

    const KeyEvaluator evaluator(key);
    std::vector<std::unique_ptr<FloatLeaf>> leaves(origins.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, origins.size()),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                              leaves[i] = fillKeyLeaf(evaluator, voxelSize, origins[i], box);
                          }
                      });
    FloatTree& tree = grid->tree();
    for (auto& leaf : leaves) {
        if (leaf) tree.addLeaf(leaf.release());
    }
    return grid;
}

openvdb::FloatGrid::Ptr buildField(const std::vector<Key>& keys, const RasterSettings& settings)
{
    if (!(settings.voxelSize > 0.0) || !std::isfinite(settings.voxelSize)) {
        throw InputError("voxel size must be finite and > 0");
    }
    const RasterEstimate estimate = estimateRaster(keys, settings.voxelSize);
    if (estimate.fieldBytes > memoryLimitBytes(settings.maxMemoryBytes)) {
        std::ostringstream detail;
        detail.precision(3);
        detail << double(estimate.keyVoxels) << " key-voxel evaluations at voxel size " << settings.voxelSize
               << "; the largest is " << keyLabel(keys[estimate.largestKey], estimate.largestKey) << " with "
               << double(estimate.largestKeyVoxels);
        checkMemory("field", estimate.fieldBytes, settings.maxMemoryBytes, detail.str());
    }

    auto field = openvdb::FloatGrid::create(0.0f);
    field->setTransform(voxelTransform(settings.voxelSize));
    field->setName("field");
    field->setGridClass(openvdb::GRID_FOG_VOLUME);

    for (const auto& [begin, end] : batchesOf(keys, settings.voxelSize)) {
        // Parallel across the batch's keys and within each.
        std::vector<openvdb::FloatGrid::Ptr> grids(end - begin);
        tbb::parallel_for(std::size_t(0), grids.size(), [&](std::size_t i) {
            grids[i] = rasterizeKey(keys[begin + i], settings.voxelSize);
        });
        // Sum in key order: SumMergeOp preserves the order of its trees.
        std::vector<FloatTree*> trees;
        trees.reserve(grids.size());
        for (auto& grid : grids) trees.push_back(&grid->tree());
        openvdb::tools::SumMergeOp<FloatTree> sum(trees, openvdb::Steal());
        openvdb::tree::DynamicNodeManager<FloatTree> nodes(field->tree());
        nodes.foreachTopDown(sum);
        if (settings.progress) settings.progress(end, keys.size());
    }
    return field;
}

openvdb::FloatGrid::Ptr buildField(const std::vector<Key>& keys, double voxelSize, const RunSettings& run)
{
    RasterSettings raster;
    raster.voxelSize = voxelSize;
    raster.maxMemoryBytes = run.maxMemoryBytes;
    raster.progress = [&run](std::size_t done, std::size_t total) {
        run.report("rasterising", total ? double(done) / double(total) : 1.0);
    };
    run.report("rasterising", 0.0);
    return buildField(keys, raster);
}

} // namespace softvdb
