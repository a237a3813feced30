#include "softvdb/grid/Rasterize.h"

#include "softvdb/core/Simd.h"
#include "softvdb/field/KeyEvaluator.h"
#include "softvdb/grid/GaugeRows.h"
#include "softvdb/grid/RoundRows.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <sstream>
#include <unordered_set>

namespace softvdb {

namespace {

using openvdb::Coord;
using openvdb::CoordBBox;
using FloatTree = openvdb::FloatTree;
using FloatLeaf = FloatTree::LeafNodeType;

std::string keyLabel(const Key& key, std::size_t index)
{
    std::string label = "key " + std::to_string(index);
    if (key.sourceLine > 0) label += " (line " + std::to_string(key.sourceLine) + ")";
    return label;
}

} // namespace

namespace {

/// The rows of fillKeyValues with f given by `valueAt(t)`, a functor the
/// compiler inlines, so the shape and kernel are dispatched on once per call,
/// not once per voxel. With kClip, each row is first cut to the key's
/// support; without, every voxel of the span is tried, for a valueAt that
/// rejects the voxels outside cheaply (a sphere's |t|² ≥ 1): a leaf's row is
/// at most 8 voxels, and cutting it costs more than trying them.
template <bool kClip, typename ValueAt> bool fillRows(const KeyEvaluator& key, double voxelSize, const CoordBBox& span,
                                                      float* values, openvdb::util::NodeMask<3>& active,
                                                      ValueAt&& valueAt)
{
    // Gauge coordinates are affine in the index: t(k) = t(k0) + (k - k0)·dt.
    const Vec3d dt = key.gaugeStep(Vec3d(0.0, 0.0, voxelSize));
    const double weight = key.signedWeight();
    bool any = false;
    for (int i = span.min().x(); i <= span.max().x(); ++i) {
        for (int j = span.min().y(); j <= span.max().y(); ++j) {
            const int k0 = span.min().z();
            const Vec3d t0 = key.gaugeCoordinates(Vec3d(i, j, k0) * voxelSize);
            int first = k0, last = span.max().z();
            if constexpr (kClip) {
                double m0, m1;
                if (!key.supportInterval(t0, dt, m0, m1)) continue;
                // Widened by a hair so rounding in the interval cannot drop a
                // voxel whose value is not exactly 0; valueAt rejects the rest.
                m0 -= 1e-9;
                m1 += 1e-9;
                first = std::max(k0, k0 + int(std::ceil(std::clamp(m0, -1.0, double(kLeafDim)))));
                last = std::min(last, k0 + int(std::floor(std::clamp(m1, -1.0, double(kLeafDim)))));
            }
            for (int k = first; k <= last; ++k) {
                const double f = valueAt(t0 + dt * double(k - k0));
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

/// Whether fillKeyValues takes fillRoundRows for this key: Falloff::value
/// for a sphere or an ellipsoid (a superellipsoid of n = 2: an anisotropic
/// particle) is K(|t|²), the same operations in the same order: q = |t|² < 1
/// puts every |t_i| below 1, and K(q) is 0 from q = 1 on.
bool takesRoundRows(const Falloff& falloff, SimdPath path)
{
    return (falloff.shape == Shape::Sphere || (falloff.shape == Shape::Superellipsoid && falloff.n == 2.0))
        && roundRowsRun(falloff.kernel.type(), path);
}

/// Whether any float of a leaf is -0.0f.
bool holdsNegativeZero(const float* values)
{
    bool any = false;
    for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
        std::uint32_t bits;
        std::memcpy(&bits, values + n, sizeof bits);
        any |= bits == 0x80000000u;
    }
    return any;
}

} // namespace

bool fillKeyValues(const KeyEvaluator& key, double voxelSize, const openvdb::Coord& origin,
                   const openvdb::CoordBBox& box, float* values, openvdb::util::NodeMask<3>& active)
{
    const CoordBBox leafBox = CoordBBox::createCube(origin, kLeafDim);
    CoordBBox span = leafBox;
    span.intersect(box);
    if (span.empty()) return false;
    const Falloff& falloff = key.falloff();
    const SimdPath path = simdPath();
    if (takesRoundRows(falloff, path)) return fillRoundRows(key, voxelSize, span, values, active, path);
    if (falloff.shape == Shape::Sphere || (falloff.shape == Shape::Superellipsoid && falloff.n == 2.0)) {
        // takesRoundRows' K(|t|²) on the scalar path.
        const KernelConstants& constants = falloff.kernel.constants();
        return withKernel(falloff.kernel.type(), [&](auto unit) {
            return fillRows<false>(key, voxelSize, span, values, active, [&](const Vec3d& t) SOFTVDB_LAMBDA_INLINE {
                const double q = t.lengthSqr();
                return q < 1.0 ? decltype(unit)::value(constants, q) : 0.0;
            });
        });
    }
    if (gaugeRowsRun(falloff, path)) return fillGaugeRows(key, voxelSize, span, values, active, path);
    return fillRows<true>(key, voxelSize, span, values, active, [&](const Vec3d& t) { return key.valueAt(t); });
}

std::unique_ptr<openvdb::FloatTree::LeafNodeType> fillKeyLeaf(const KeyEvaluator& key, double voxelSize,
                                                              const openvdb::Coord& origin,
                                                              const openvdb::CoordBBox& box)
{
    auto leaf = std::make_unique<FloatLeaf>(origin, 0.0f, false);
    if (!fillKeyValues(key, voxelSize, origin, box, leaf->buffer().data(), leaf->getValueMask())) return nullptr;
    return leaf;
}

RasterEstimate estimateRaster(const std::vector<Key>& keys, double voxelSize)
{
    RasterEstimate estimate;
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
                for (int z = lo(box.min().z()); z <= box.max().z(); z += edge)
                    seen.insert(blockId(Coord(x, y, z), log2Edge));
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
        if (box.empty()) continue;
        leaves += leafCount(box);
        level1 += countNodes(box, 7, level1Seen);
        level2 += countNodes(box, 12, level2Seen);
    }
    level1 += double(level1Seen.size());
    level2 += double(level2Seen.size());
    // Overlapping keys share leaves: where the list is small enough to make,
    // count the union exactly (the build makes the same list anyway).
    constexpr double kExactUnionTouches = 16e6;
    if (leaves <= kExactUnionTouches) {
        std::vector<Coord> origins;
        origins.reserve(std::size_t(leaves));
        for (const Key& key : keys) {
            const CoordBBox box = keyIndexBounds(key, voxelSize);
            if (box.empty()) continue;
            const auto lo = [](int v) { return v & ~(kLeafDim - 1); };
            for (int x = lo(box.min().x()); x <= box.max().x(); x += kLeafDim)
                for (int y = lo(box.min().y()); y <= box.max().y(); y += kLeafDim)
                    for (int z = lo(box.min().z()); z <= box.max().z(); z += kLeafDim) origins.emplace_back(x, y, z);
        }
        tbb::parallel_sort(origins.begin(), origins.end());
        const double distinct = double(std::unique(origins.begin(), origins.end()) - origins.begin());
        estimate.leafTouches = leaves;
        leaves = distinct;
    } else {
        estimate.leafTouches = leaves;
    }
    // The (leaf, key) list the field is built from, twice while it is sorted.
    const double touchBytes =
        2.0 * estimate.leafTouches * (sizeof(std::pair<Coord, std::uint32_t>) + sizeof(std::uint32_t));
    estimate.fieldBytes = leaves * kLeafBytes + level1 * kLevel1NodeBytes + level2 * kLevel2NodeBytes + touchBytes;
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

std::unique_ptr<FloatLeaf> sumKeyLeaves(const Coord& origin, const std::uint32_t* keys, std::size_t count,
                                        const std::vector<KeyEvaluator>& evaluators,
                                        const std::vector<openvdb::CoordBBox>& boxes, double voxelSize)
{
    const openvdb::CoordBBox leafBox = openvdb::CoordBBox::createCube(origin, kLeafDim);
    const SimdPath path = simdPath();
    std::unique_ptr<FloatLeaf> sum;
    // Whether round keys may add their rows into the sum in place. A key's
    // term, summed as a leaf of its own, adds + 0.0f to every voxel it does
    // not reach, and that changes only a -0. A sum holds a -0 only if the
    // first key stored one (x + y is -0 only for -0 + -0), so without one
    // the in-place rows give the same bits and skip the clear and the add.
    bool inPlace = false;
    std::array<float, FloatLeaf::SIZE> term;
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint32_t k = keys[i];
        if (!boxes[k].hasOverlap(leafBox)) continue;
        if (!sum) {
            // Filled in place: the first key's leaf is the sum so far.
            auto leaf = std::make_unique<FloatLeaf>(origin, 0.0f, false);
            if (fillKeyValues(evaluators[k], voxelSize, origin, boxes[k], leaf->buffer().data(),
                              leaf->getValueMask())) {
                sum = std::move(leaf);
                inPlace = !holdsNegativeZero(sum->buffer().data());
            }
            continue;
        }
        if (inPlace && takesRoundRows(evaluators[k].falloff(), path)) {
            CoordBBox span = leafBox;
            span.intersect(boxes[k]);
            fillRoundRows(evaluators[k], voxelSize, span, sum->buffer().data(), sum->getValueMask(), path,
                          RowWrite::Add);
            continue;
        }
        term.fill(0.0f);
        openvdb::util::NodeMask<3> active;
        if (!fillKeyValues(evaluators[k], voxelSize, origin, boxes[k], term.data(), active)) continue;
        float* data = sum->buffer().data();
        for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) data[n] += term[n];
        sum->getValueMask() |= active;
    }
    return sum;
}

openvdb::FloatGrid::Ptr buildField(const std::vector<Key>& keys, const RasterSettings& settings)
{
    if (!(settings.voxelSize > 0.0) || !std::isfinite(settings.voxelSize)) {
        throw InputError("voxel size must be finite and > 0");
    }
    const double h = settings.voxelSize;
    const RasterEstimate estimate = estimateRaster(keys, h);
    if (estimate.fieldBytes > memoryLimitBytes(settings.maxMemoryBytes)) {
        std::ostringstream detail;
        detail.precision(3);
        detail << double(estimate.keyVoxels) << " key-voxel evaluations at voxel size " << h << "; the largest is "
               << keyLabel(keys[estimate.largestKey], estimate.largestKey) << " with "
               << double(estimate.largestKeyVoxels);
        checkMemory("field", estimate.fieldBytes, settings.maxMemoryBytes, detail.str());
    }

    // Every (leaf, key) a key's index box touches, sorted: the leaves with
    // their keys in key order. Each leaf is then summed on its own, in
    // parallel, exactly as SumMergeOp sums per-key grids in key order.
    std::vector<KeyEvaluator> evaluators;
    std::vector<CoordBBox> boxes;
    evaluators.reserve(keys.size());
    boxes.reserve(keys.size());
    std::vector<std::pair<Coord, std::uint32_t>> touches;
    touches.reserve(std::size_t(std::min(estimate.leafTouches, 1e9)));
    for (std::uint32_t k = 0; k < keys.size(); ++k) {
        evaluators.emplace_back(keys[k]);
        boxes.push_back(keyIndexBounds(keys[k], h));
        const CoordBBox& box = boxes.back();
        if (box.empty()) continue;
        const auto lo = [](int v) { return v & ~(kLeafDim - 1); };
        for (int x = lo(box.min().x()); x <= box.max().x(); x += kLeafDim)
            for (int y = lo(box.min().y()); y <= box.max().y(); y += kLeafDim)
                for (int z = lo(box.min().z()); z <= box.max().z(); z += kLeafDim)
                    touches.emplace_back(Coord(x, y, z), k);
    }
    tbb::parallel_sort(touches.begin(), touches.end());
    std::vector<std::size_t> starts; // where each leaf's run of keys begins
    for (std::size_t i = 0; i < touches.size(); ++i) {
        if (i == 0 || touches[i].first != touches[i - 1].first) starts.push_back(i);
    }
    starts.push_back(touches.size());
    std::vector<std::uint32_t> order(touches.size());
    for (std::size_t i = 0; i < touches.size(); ++i) order[i] = touches[i].second;

    const std::size_t leafCount = starts.size() - 1;
    std::vector<std::unique_ptr<FloatLeaf>> leaves(leafCount);
    constexpr std::size_t kBatch = 8192; // leaves between progress reports
    for (std::size_t begin = 0; begin < leafCount; begin += kBatch) {
        const std::size_t end = std::min(leafCount, begin + kBatch);
        tbb::parallel_for(begin, end, [&](std::size_t i) {
            leaves[i] = sumKeyLeaves(touches[starts[i]].first, order.data() + starts[i], starts[i + 1] - starts[i],
                                     evaluators, boxes, h);
        });
        if (settings.progress)
            settings.progress(std::size_t(double(keys.size()) * double(end) / double(leafCount)), keys.size());
    }

    auto field = openvdb::FloatGrid::create(0.0f);
    field->setTransform(voxelTransform(h));
    field->setName("field");
    field->setGridClass(openvdb::GRID_FOG_VOLUME);
    for (auto& leaf : leaves) {
        if (leaf) field->tree().addLeaf(leaf.release());
    }
    if (settings.progress) settings.progress(keys.size(), keys.size());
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
