#include "softvdb/grid/BandField.h"

#include "softvdb/core/Memory.h"
#include "softvdb/field/KeyEvaluator.h"
#include "softvdb/grid/Lattice.h"
#include "softvdb/grid/Rasterize.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>

namespace softvdb {

namespace {

using openvdb::Coord;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;

// A record per surface leaf, its key list and its neighbour entries.
constexpr double kBytesPerCellRecord = 64.0;

SurfaceCells classify(const std::vector<Key>& keys, double magic, double voxelSize, double maxMemoryBytes)
{
    SurfaceCellSettings settings;
    settings.voxelSize = voxelSize;
    settings.leafVoxels = kLeafDim;
    settings.maxMemoryBytes = maxMemoryBytes;
    // What each surface leaf costs at least: its record and its own leaf.
    // The neighbours it brings are counted once the leaves are known
    // (estimateOf), before any is rasterised.
    settings.bytesPerLeaf = kBytesPerCellRecord + kLeafBytes;
    settings.floatSums = true; // the grid sums float terms in float
    return findSurfaceCells(keys, magic, settings);
}

/// The surface leaves' origins, sorted.
std::vector<Coord> surfaceOrigins(const SurfaceCells& cells)
{
    std::vector<Coord> origins;
    origins.reserve(cells.leaves.size());
    for (const SurfaceLeaf& leaf : cells.leaves) origins.push_back(leaf.origin);
    tbb::parallel_sort(origins.begin(), origins.end());
    return origins;
}

/// The surface leaves and their 26 neighbours, sorted and unique: an upper
/// bound on the leaves a band field rasterises.
std::vector<Coord> dilatedLeaves(const SurfaceCells& cells)
{
    std::vector<Coord> origins;
    origins.reserve(cells.leaves.size() * 27);
    for (const SurfaceLeaf& leaf : cells.leaves) {
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz)
                    origins.push_back(leaf.origin.offsetBy(dx * kLeafDim, dy * kLeafDim, dz * kLeafDim));
    }
    tbb::parallel_sort(origins.begin(), origins.end());
    origins.erase(std::unique(origins.begin(), origins.end()), origins.end());
    return origins;
}

/// Whether a neighbour of a surface leaf, on the side `offset` (each -1, 0
/// or 1), must hold exact values: some voxel of the leaf next to it lies on
/// the other side of M than the neighbour does throughout, so a voxel edge
/// between them crosses M and volumeToMesh interpolates along it.
bool neighbourNeeded(const FloatLeaf* leaf, const Coord& offset, bool neighbourInside, float magic)
{
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = offset[a] > 0 ? kLeafDim - 1 : 0;
        hi[a] = offset[a] < 0 ? 0 : kLeafDim - 1;
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
        for (int j = lo[1]; j <= hi[1]; ++j)
            for (int k = lo[2]; k <= hi[2]; ++k) {
                const float v = leaf ? leaf->getValue(FloatLeaf::coordToOffset(Coord(i, j, k))) : 0.0f;
                if (!(v < magic) != neighbourInside) return true; // volumeToMesh's inside is v < iso
            }
    return false;
}

/// A leaf's 512 voxels as bits, one 64-bit word per x slice, bit y·8 + z:
/// the order of FloatLeaf's offsets (x·64 + y·8 + z).
using LeafBits = std::array<std::uint64_t, kLeafDim>;

constexpr std::uint64_t kAllBits = ~std::uint64_t(0);
constexpr std::uint64_t kZLow = 0x0101010101010101ull; // z = 0 in every row
constexpr std::uint64_t kYLow = 0xffull;               // y = 0

/// How far from a voxel edge that crosses M volumeToMesh reads values: the
/// cells around the edge hold its ends within one voxel, and at adaptivity
/// above 0 the central-difference gradient at a cell's first corner reaches
/// one voxel further. Signs it reads from anywhere, and a tile keeps them.
constexpr int kCrossingReach = 2;

/// The voxels of a neighbour on the side `offset` (each -1, 0 or 1) within
/// kCrossingReach voxels of the leaf.
LeafBits reachOf(const Coord& offset)
{
    const auto near = [&](int axis, int c) {
        return offset[axis] > 0 ? c < kCrossingReach : offset[axis] < 0 ? c >= kLeafDim - kCrossingReach : true;
    };
    LeafBits bits{};
    for (int x = 0; x < kLeafDim; ++x)
        for (int y = 0; y < kLeafDim; ++y)
            for (int z = 0; z < kLeafDim; ++z) {
                if (near(0, x) && near(1, y) && near(2, z)) bits[x] |= std::uint64_t(1) << (y * kLeafDim + z);
            }
    return bits;
}

bool anyBits(const LeafBits& a, const LeafBits& b)
{
    std::uint64_t any = 0;
    for (int x = 0; x < kLeafDim; ++x) any |= a[x] & b[x];
    return any != 0;
}

/// For a mesh: a band leaf none of whose voxels lies within kCrossingReach
/// of the ends of a voxel edge that crosses M is one volumeToMesh reads only
/// for its sides, and its sides are all alike (an edge inside it would
/// cross M otherwise). It becomes an inactive tile of its lowest value when
/// it is inside M, and the background (0, below M) when it is outside, so
/// the polygons and their vertices stay the same to the bit at any
/// adaptivity, and the leaf is freed before they are found. A fluid's band
/// is mostly such leaves: the keys' bounds prove no leaf of it inside or
/// outside, since a particle's lower bound over a leaf is 0.
void freeUncrossedLeaves(openvdb::FloatTree& tree, const std::vector<Coord>& origins,
                         std::vector<std::unique_ptr<FloatLeaf>>& leaves, const std::vector<Coord>& extraOrigins,
                         std::vector<std::unique_ptr<FloatLeaf>>& extraLeaves, float magic)
{
    // The surface leaves and their neighbours, judged alike: one list.
    std::vector<const Coord*> origin;
    std::vector<std::unique_ptr<FloatLeaf>*> leaf;
    for (std::size_t i = 0; i < leaves.size(); ++i) {
        if (leaves[i]) origin.push_back(&origins[i]), leaf.push_back(&leaves[i]);
    }
    for (std::size_t i = 0; i < extraLeaves.size(); ++i) {
        if (extraLeaves[i]) origin.push_back(&extraOrigins[i]), leaf.push_back(&extraLeaves[i]);
    }
    const std::size_t count = leaf.size();
    // Each leaf's voxels below M (volumeToMesh's inside is v < iso), its
    // lowest value, and whether it holds a NaN (a float sum overflowed
    // against a negative key): such a leaf always stays.
    std::vector<LeafBits> below(count);
    std::vector<float> low(count);
    std::vector<char> nan(count, 0);
    tbb::parallel_for(std::size_t(0), count, [&](std::size_t n) {
        const float* v = (*leaf[n])->buffer().data();
        float lowest = v[0];
        LeafBits bits{};
        for (openvdb::Index k = 0; k < FloatLeaf::SIZE; ++k) {
            if (v[k] < magic) bits[k >> 6] |= std::uint64_t(1) << (k & 63);
            if (v[k] != v[k]) nan[n] = 1;
            lowest = v[k] < lowest ? v[k] : lowest;
        }
        below[n] = bits;
        low[n] = lowest;
    });
    // Each band leaf's index + 1 as a voxel of a coarse tree (its origin /
    // 8): cached look-ups, not binary searches.
    const auto coarse = [](const Coord& c) { return Coord(c.x() >> 3, c.y() >> 3, c.z() >> 3); };
    openvdb::Int32Tree index(0);
    {
        openvdb::tree::ValueAccessor<openvdb::Int32Tree> set(index);
        for (std::size_t n = 0; n < count; ++n) set.setValueOn(coarse(*origin[n]), std::int32_t(n + 1));
    }
    // The sides of a neighbouring leaf's voxels: a band leaf's own, else a
    // tile's or the background's, the same throughout.
    const auto sidesAt = [&](const openvdb::tree::ValueAccessor<const openvdb::Int32Tree>& bandIndex,
                             const openvdb::tree::ValueAccessor<const openvdb::FloatTree>& tiles,
                             const Coord& at) -> LeafBits {
        const std::int32_t n = bandIndex.getValue(coarse(at));
        if (n > 0) return below[std::size_t(n - 1)];
        LeafBits same;
        same.fill(tiles.getValue(at) < magic ? kAllBits : 0);
        return same;
    };

    // The ends of the crossing edges in each leaf: within it along z, y and
    // x, then across its six faces.
    std::vector<LeafBits> ends(count);
    tbb::parallel_for(std::size_t(0), count, [&](std::size_t n) {
        const openvdb::tree::ValueAccessor<const openvdb::Int32Tree> bandIndex(index);
        const openvdb::tree::ValueAccessor<const openvdb::FloatTree> tiles(tree);
        const LeafBits& s = below[n];
        const Coord& o = *origin[n];
        LeafBits e{};
        for (int x = 0; x < kLeafDim; ++x) {
            const std::uint64_t z = (s[x] ^ (s[x] >> 1)) & ~(kZLow << 7);   // edge z → z + 1, z < 7
            const std::uint64_t y = (s[x] ^ (s[x] >> 8)) & (kAllBits >> 8); // edge y → y + 1, y < 7
            e[x] |= z | (z << 1) | y | (y << 8);
            if (x + 1 < kLeafDim) {
                const std::uint64_t d = s[x] ^ s[x + 1];
                e[x] |= d;
                e[x + 1] |= d;
            }
        }
        const LeafBits px = sidesAt(bandIndex, tiles, o.offsetBy(kLeafDim, 0, 0));
        const LeafBits mx = sidesAt(bandIndex, tiles, o.offsetBy(-kLeafDim, 0, 0));
        const LeafBits py = sidesAt(bandIndex, tiles, o.offsetBy(0, kLeafDim, 0));
        const LeafBits my = sidesAt(bandIndex, tiles, o.offsetBy(0, -kLeafDim, 0));
        const LeafBits pz = sidesAt(bandIndex, tiles, o.offsetBy(0, 0, kLeafDim));
        const LeafBits mz = sidesAt(bandIndex, tiles, o.offsetBy(0, 0, -kLeafDim));
        e[kLeafDim - 1] |= s[kLeafDim - 1] ^ px[0];
        e[0] |= s[0] ^ mx[kLeafDim - 1];
        for (int x = 0; x < kLeafDim; ++x) {
            e[x] |= (((s[x] >> 56) ^ py[x]) & kYLow) << 56;
            e[x] |= (s[x] ^ (my[x] >> 56)) & kYLow;
            e[x] |= (((s[x] >> 7) ^ pz[x]) & kZLow) << 7;
            e[x] |= (s[x] ^ (mz[x] >> 7)) & kZLow;
        }
        ends[n] = e;
    });

    // Decided on the whole band first, then applied: a freed leaf is never
    // read as a neighbour before every leaf has been judged.
    std::array<LeafBits, 27> reach;
    for (int d = 0; d < 27; ++d) reach[d] = reachOf(Coord(d / 9 - 1, d / 3 % 3 - 1, d % 3 - 1));
    std::vector<char> freed(count, 0);
    tbb::parallel_for(std::size_t(0), count, [&](std::size_t n) {
        if (nan[n]) return;
        bool same = true;
        for (int x = 0; x < kLeafDim; ++x) same = same && below[n][x] == below[n][0];
        if (!same || (below[n][0] != 0 && below[n][0] != kAllBits)) return;
        const openvdb::tree::ValueAccessor<const openvdb::Int32Tree> bandIndex(index);
        for (int d = 0; d < 27; ++d) {
            const Coord c =
                origin[n]->offsetBy((d / 9 - 1) * kLeafDim, (d / 3 % 3 - 1) * kLeafDim, (d % 3 - 1) * kLeafDim);
            const std::int32_t m = bandIndex.getValue(coarse(c));
            if (m > 0 && anyBits(ends[std::size_t(m - 1)], reach[d])) return;
        }
        // Outside M over an interior tile would read as inside once freed;
        // the keys' bounds rule that out, and this keeps it so.
        if (below[n][0] != 0 && !(tree.getValue(*origin[n]) < magic)) return;
        freed[n] = 1;
    });
    for (std::size_t n = 0; n < count; ++n) {
        if (!freed[n]) continue;
        leaf[n]->reset();
        if (below[n][0] == 0) tree.addTile(1, *origin[n], low[n], false);
    }
}

/// The internal nodes a set of leaf-aligned origins needs, at one level.
std::size_t parentCount(std::vector<Coord> origins, int log2Size)
{
    const int mask = ~((1 << log2Size) - 1);
    for (Coord& c : origins) c = Coord(c.x() & mask, c.y() & mask, c.z() & mask);
    tbb::parallel_sort(origins.begin(), origins.end());
    return std::size_t(std::unique(origins.begin(), origins.end()) - origins.begin());
}

BandEstimate estimateOf(const SurfaceCells& cells, const std::vector<Coord>& band)
{
    BandEstimate estimate;
    estimate.surfaceLeaves = cells.leaves.size();
    estimate.bandLeaves = band.size();
    estimate.interiorCells = cells.interior.size();
    // Interior cells add tiles to the internal nodes that hold them.
    std::vector<Coord> occupied = band;
    for (const InteriorCell& cell : cells.interior) occupied.push_back(cell.origin);
    estimate.bytes = double(band.size()) * kLeafBytes + double(parentCount(occupied, 7)) * kLevel1NodeBytes
        + double(parentCount(occupied, 12)) * kLevel2NodeBytes
        + double(cells.leaves.size() + cells.interior.size()) * kBytesPerCellRecord
        + double(cells.keys.size()) * sizeof(std::uint32_t);
    estimate.meshBytes = estimate.bytes + double(cells.leaves.size()) * kMeshBytesPerSurfaceLeaf;
    estimate.levelSetBytes = estimate.bytes + double(cells.leaves.size()) * kLevelSetBytesPerSurfaceLeaf;
    return estimate;
}

} // namespace

BandEstimate estimateBand(const std::vector<Key>& keys, double magic, double voxelSize, double maxMemoryBytes)
{
    try {
        const SurfaceCells cells = classify(keys, magic, voxelSize, maxMemoryBytes);
        return estimateOf(cells, dilatedLeaves(cells));
    } catch (const MemoryLimitError& e) {
        // Too large to classify under the limit: at least what the refusal said.
        BandEstimate estimate;
        estimate.bytes = estimate.meshBytes = estimate.levelSetBytes = e.neededBytes();
        estimate.counted = false;
        return estimate;
    }
}

BandField buildBandField(const std::vector<Key>& keys, double magic, double voxelSize, const RunSettings& run,
                         BandUse use, int attributeChannels)
{
    if (!(voxelSize > 0.0) || !std::isfinite(voxelSize)) throw InputError("voxel size must be finite and > 0");
    run.report("surface bounds", 0.0);
    BandField band;
    band.cells = classify(keys, magic, voxelSize, run.maxMemoryBytes);
    // Checked twice, each time before the leaves are allocated: with the
    // surface leaves alone, and once the neighbours that must be exact are
    // known (a fluid's surface needs about a fifth of the 26 neighbours
    // that estimateBand's upper bound counts).
    const auto check = [&](const BandEstimate& estimate) {
        const double attributeBytes =
            double(attributeChannels) * double(estimate.surfaceLeaves) * kAttributeChannelBytesPerSurfaceLeaf;
        const double neededBytes = use == BandUse::Mesh ? estimate.meshBytes
            : use == BandUse::LevelSet                  ? estimate.levelSetBytes + attributeBytes
                                                        : estimate.bytes;
        if (neededBytes > memoryLimitBytes(run.maxMemoryBytes)) {
            std::ostringstream detail;
            detail.precision(3);
            detail << double(estimate.surfaceLeaves) << " leaves of 8³ voxels on the surface";
            if (estimate.bandLeaves > estimate.surfaceLeaves) {
                detail << " and " << double(estimate.bandLeaves - estimate.surfaceLeaves) << " next to it";
            }
            detail << " at voxel size " << voxelSize;
            checkMemory(use == BandUse::Mesh           ? "mesh"
                            : use == BandUse::LevelSet ? "surface level set"
                                                       : "surface band",
                        neededBytes, run.maxMemoryBytes, detail.str());
        }
    };
    const std::vector<Coord> surface = surfaceOrigins(band.cells);
    band.estimate = estimateOf(band.cells, surface);
    check(band.estimate);

    // Each key's own: built in parallel (classify has already taken every
    // key's index box, so none throws here).
    std::vector<KeyEvaluator> evaluators(keys.size());
    std::vector<openvdb::CoordBBox> boxes(keys.size());
    tbb::parallel_for(std::size_t(0), keys.size(), [&](std::size_t k) {
        evaluators[k] = KeyEvaluator(keys[k]);
        boxes[k] = keyIndexBounds(keys[k], voxelSize);
    });

    band.grid = openvdb::FloatGrid::create(0.0f);
    band.grid->setTransform(voxelTransform(voxelSize));
    band.grid->setName("field");
    band.grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    openvdb::FloatTree& tree = band.grid->tree();
    // The tiles first: they say which side of M every other leaf is on.
    const float above = std::nextafter(float(magic), INFINITY);
    for (const InteriorCell& cell : band.cells.interior) {
        fillCell(tree, cell.origin, cell.size, std::max(float(cell.low), above));
    }

    // The surface leaves, then the neighbours that a crossing voxel edge
    // reaches into; the leaves stay out of the tree until both are done.
    run.report("rasterising", 0.0);
    std::vector<std::unique_ptr<FloatLeaf>> leaves(surface.size());
    // A surface leaf's keys are those whose bounds reach it; a neighbour's,
    // its root cell's that reach it.
    std::vector<std::uint32_t> byOrigin(band.cells.leaves.size());
    for (std::uint32_t i = 0; i < byOrigin.size(); ++i) byOrigin[i] = i;
    tbb::parallel_sort(byOrigin.begin(), byOrigin.end(), [&](std::uint32_t a, std::uint32_t b) {
        return band.cells.leaves[a].origin < band.cells.leaves[b].origin;
    });
    const auto keysOf = [&](const Coord& origin,
                            std::vector<std::uint32_t>& scratch) -> std::pair<const std::uint32_t*, std::size_t> {
        const auto it =
            std::lower_bound(byOrigin.begin(), byOrigin.end(), origin,
                             [&](std::uint32_t i, const Coord& c) { return band.cells.leaves[i].origin < c; });
        if (it != byOrigin.end() && band.cells.leaves[*it].origin == origin) {
            const SurfaceLeaf& leaf = band.cells.leaves[*it];
            return {band.cells.keys.data() + leaf.firstKey, leaf.keyCount};
        }
        const BBoxd box = band.cells.box(origin, kLeafDim);
        scratch.clear();
        for (const std::uint32_t k : band.cells.candidateKeys(origin)) {
            if (keys[k].rangeOver(box).reaches) scratch.push_back(k);
        }
        return {scratch.data(), scratch.size()};
    };
    const auto rasterise = [&](const std::vector<Coord>& origins, std::vector<std::unique_ptr<FloatLeaf>>& out,
                               double from, double to) {
        constexpr std::size_t kBatch = 4096; // leaves between progress reports
        for (std::size_t begin = 0; begin < origins.size(); begin += kBatch) {
            const std::size_t end = std::min(origins.size(), begin + kBatch);
            tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  std::vector<std::uint32_t> scratch;
                                  for (std::size_t i = r.begin(); i != r.end(); ++i) {
                                      const auto [list, count] = keysOf(origins[i], scratch);
                                      out[i] = sumKeyLeaves(origins[i], list, count, evaluators, boxes, voxelSize);
                                  }
                              });
            run.report("rasterising", from + (to - from) * double(end) / double(origins.size()));
        }
    };
    rasterise(surface, leaves, 0.0, 0.6);
    // The surface leaves' key lists are spent (a neighbour leaf takes its
    // keys from its root cell): freed before the neighbours are allocated. A
    // fluid's lists hold about fifty keys a particle, 200 bytes.
    std::vector<std::uint32_t>().swap(band.cells.keys);
    for (SurfaceLeaf& leaf : band.cells.leaves) leaf.firstKey = leaf.keyCount = 0;

    std::vector<std::vector<Coord>> needed(surface.size());
    tbb::parallel_for(std::size_t(0), surface.size(), [&](std::size_t i) {
        const openvdb::tree::ValueAccessor<const openvdb::FloatTree> tiles(tree);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    if (dx == 0 && dy == 0 && dz == 0) continue;
                    const Coord neighbour = surface[i].offsetBy(dx * kLeafDim, dy * kLeafDim, dz * kLeafDim);
                    if (std::binary_search(surface.begin(), surface.end(), neighbour)) continue;
                    const bool inside = !(tiles.getValue(neighbour) < float(magic));
                    if (neighbourNeeded(leaves[i].get(), Coord(dx, dy, dz), inside, float(magic))) {
                        needed[i].push_back(neighbour);
                    }
                }
    });
    std::vector<Coord> extra;
    for (const auto& list : needed) extra.insert(extra.end(), list.begin(), list.end());
    tbb::parallel_sort(extra.begin(), extra.end());
    extra.erase(std::unique(extra.begin(), extra.end()), extra.end());

    band.bandLeaves = surface;
    band.bandLeaves.insert(band.bandLeaves.end(), extra.begin(), extra.end());
    tbb::parallel_sort(band.bandLeaves.begin(), band.bandLeaves.end());
    band.estimate = estimateOf(band.cells, band.bandLeaves);
    check(band.estimate);
    std::vector<std::unique_ptr<FloatLeaf>> extraLeaves(extra.size());
    rasterise(extra, extraLeaves, 0.6, 1.0);

    if (use == BandUse::Mesh) freeUncrossedLeaves(tree, surface, leaves, extra, extraLeaves, float(magic));
    // A band leaf inside an interior cell replaces that tile.
    for (auto& leaf : leaves) {
        if (leaf) tree.addLeaf(leaf.release());
    }
    for (auto& leaf : extraLeaves) {
        if (leaf) tree.addLeaf(leaf.release());
    }
    return band;
}

} // namespace softvdb
