#include "softvdb/grid/LevelSet.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/field/KeyEvaluator.h"
#include "softvdb/field/NearTerms.h"
#include "softvdb/field/RayField.h"
#include "softvdb/field/RayLanes.h"
#include "softvdb/field/RayMarch.h"
#include "softvdb/grid/Lattice.h"

#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/Prune.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>

namespace softvdb {

namespace {

using openvdb::Coord;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using MaskTree = openvdb::MaskTree;
using MaskLeaf = MaskTree::LeafNodeType;

/// A leaf's voxels as 8 words of 64 bits, bit y·8 + z of word x: which are
/// inside (!(v < M), volumeToMesh's convention).
using LeafBits = std::array<std::uint64_t, 8>;

LeafBits insideBits(const FloatLeaf& leaf, float magic)
{
    LeafBits bits{};
    const float* values = leaf.buffer().data();
    for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
        if (!(values[n] < magic)) bits[n >> 6] |= std::uint64_t(1) << (n & 63);
    }
    return bits;
}

/// The same for a region without a leaf: all inside or all outside.
LeafBits uniformBits(bool inside)
{
    LeafBits bits;
    bits.fill(inside ? ~std::uint64_t(0) : 0);
    return bits;
}

/// The voxels whose face neighbour lies on the other side of M, as the band
/// field's values tell, found with word operations on the inside bits.
MaskTree::Ptr crossingVoxels(const openvdb::FloatGrid& band, float magic)
{
    std::vector<const FloatLeaf*> leaves;
    band.tree().getNodes(leaves);
    constexpr std::uint64_t kNotTopZ = 0x7f7f7f7f7f7f7f7full; // z < 7
    std::vector<std::unique_ptr<MaskLeaf>> masks(leaves.size());
    tbb::parallel_for(std::size_t(0), leaves.size(), [&](std::size_t i) {
        const openvdb::tree::ValueAccessor<const openvdb::FloatTree> values(band.tree());
        const FloatLeaf& leaf = *leaves[i];
        const int dim = int(FloatLeaf::DIM);
        const LeafBits in = insideBits(leaf, magic);
        // The neighbour leaves' inside bits across the six faces.
        const auto bitsAt = [&](const Coord& origin) {
            const FloatLeaf* other = values.probeConstLeaf(origin);
            return other ? insideBits(*other, magic) : uniformBits(!(values.getValue(origin) < magic));
        };
        const LeafBits xm = bitsAt(leaf.origin().offsetBy(-dim, 0, 0)), xp = bitsAt(leaf.origin().offsetBy(dim, 0, 0));
        const LeafBits ym = bitsAt(leaf.origin().offsetBy(0, -dim, 0)), yp = bitsAt(leaf.origin().offsetBy(0, dim, 0));
        const LeafBits zm = bitsAt(leaf.origin().offsetBy(0, 0, -dim)), zp = bitsAt(leaf.origin().offsetBy(0, 0, dim));
        LeafBits crossing{};
        for (int x = 0; x < 8; ++x) {
            const std::uint64_t w = in[x];
            // The neighbour's bit at each voxel's place, direction by direction.
            const std::uint64_t zUp = ((w >> 1) & kNotTopZ) | ((zp[x] & ~(kNotTopZ << 1) & 0x0101010101010101ull) << 7);
            const std::uint64_t zDown = ((w << 1) & (kNotTopZ << 1)) | ((zm[x] >> 7) & 0x0101010101010101ull);
            const std::uint64_t yUp = (w >> 8) | ((yp[x] & 0xffull) << 56);
            const std::uint64_t yDown = (w << 8) | (ym[x] >> 56);
            const std::uint64_t xUp = x < 7 ? in[x + 1] : xp[0];
            const std::uint64_t xDown = x > 0 ? in[x - 1] : xm[7];
            crossing[x] = (w ^ zUp) | (w ^ zDown) | (w ^ yUp) | (w ^ yDown) | (w ^ xUp) | (w ^ xDown);
        }
        auto mask = std::make_unique<MaskLeaf>(leaf.origin(), false);
        bool any = false;
        for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
            if (crossing[n >> 6] >> (n & 63) & 1) {
                mask->setValueOn(n);
                any = true;
            }
        }
        if (any) masks[i] = std::move(mask);
    });
    auto tree = std::make_shared<MaskTree>(false);
    for (auto& mask : masks) {
        if (mask) tree->addLeaf(mask.release());
    }
    return tree;
}

/// The keys that can reach a world box, in key order (their evaluators'
/// bounds, each key's world box found once). A key is listed by every root
/// cell it meets, so a thread marks the keys it has seen in this call
/// instead of testing and sorting each again: with small keys (particles)
/// a leaf's reach meets dozens of root cells that each list hundreds.
std::vector<std::uint32_t> keysNear(const SurfaceCells& cells, const std::vector<KeyEvaluator>& keys, const BBoxd& box)
{
    thread_local std::vector<std::uint32_t> seenIn; // the call that last saw each key
    thread_local std::uint32_t call = 0;
    if (seenIn.size() != keys.size() || ++call == 0) {
        seenIn.assign(keys.size(), 0);
        call = 1;
    }
    const double h = cells.voxelSize;
    const int root = cells.rootVoxels;
    const auto rootOf = [&](double world) { return int(std::floor(std::floor(world / h) / root)) * root; };
    std::vector<std::uint32_t> found;
    for (int x = rootOf(box.min()[0]); x <= rootOf(box.max()[0]) + root; x += root)
        for (int y = rootOf(box.min()[1]); y <= rootOf(box.max()[1]) + root; y += root)
            for (int z = rootOf(box.min()[2]); z <= rootOf(box.max()[2]) + root; z += root) {
                for (const std::uint32_t k : cells.candidateKeys(Coord(x, y, z))) {
                    if (seenIn[k] == call) continue;
                    seenIn[k] = call;
                    if (keys[k].bounds().hasOverlap(box)) found.push_back(k);
                }
            }
    std::sort(found.begin(), found.end());
    return found;
}

/// How far past a Newton step's guess the window of newtonCrossing reaches.
constexpr double kNewtonWindow = 1.25;

/// The crossing of F = M on [0, length] where a Newton step from 0 puts it,
/// for a line along which F starts `gap` below M and rises at `slope`; or
/// nothing, and the full march decides. Rigorous where it answers: the
/// segment bound must show F rising all through a window around the guess,
/// so the crossing in it is the first and only one, and the secant steps
/// stop when the least slope puts it within the tolerance of the step.
/// Near the surface that takes one bound and two values, where the march
/// takes a bound and five.
template <typename Field> std::optional<double> newtonCrossing(const Field& field, double gap, double slope,
                                                               double length, const MarchSettings& settings)
{
    const double guess = gap / slope;
    const double end = kNewtonWindow * guess;
    if (!(end > 0.0 && end <= length)) return std::nullopt;
    const double least = field.bound(0.0, end).slopeLow;
    if (!(least > 0.0)) return std::nullopt;
    const double close = least * settings.tolerance;
    double s0 = 0.0, g0 = -gap, s1 = guess;
    for (int step = 0; step < 4; ++step) {
        const double g1 = field.value(s1) - settings.magic;
        if (g1 >= 0.0 && g1 <= close) return s1; // the crossing lies in [s1 - g1/least, s1]
        if (g1 < 0.0 && -g1 <= close) {
            // F reaches M by s1 + |g1|/least, if that is still in the window.
            const double reached = s1 - g1 / least;
            return reached <= end ? std::optional<double>(reached) : std::nullopt;
        }
        const double next = s1 - g1 * (s1 - s0) / (g1 - g0);
        if (!(next > 0.0 && next < end)) return std::nullopt;
        s0 = s1;
        g0 = g1;
        s1 = next;
    }
    return std::nullopt;
}

/// A band voxel's result: the signed field value and the nearest crossing
/// found, as an offset from the voxel centre.
struct VoxelFoot
{
    openvdb::Vec3f offset{NAN}; // NaN when no crossing was found; the distance is its length
    bool inside = false;

    bool found() const { return !std::isnan(offset[0]); }
    double distance() const { return found() ? double(offset.length()) : INFINITY; }
};

/// The set bits of a word. Debian's compiler targets x86-64 without POPCNT,
/// where the builtin is a call into libgcc, and the band passes take one
/// per neighbour read.
inline std::uint32_t bitCount(std::uint64_t x)
{
    x = x - ((x >> 1) & 0x5555555555555555ull);
    x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
    x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
    return std::uint32_t((x * 0x0101010101010101ull) >> 56);
}

/// A mask leaf and where its band voxels' results start in the arrays that
/// hold one entry per band voxel, in offset order.
struct LeafRecord
{
    Coord origin;
    const MaskLeaf* mask = nullptr;
    std::size_t first = 0;
    std::array<std::uint32_t, 8> wordBase{}; // band voxels before each 64-bit word of the mask

    void index(const MaskLeaf& m, std::size_t start)
    {
        origin = m.origin();
        mask = &m;
        first = start;
        std::uint32_t count = 0;
        for (int w = 0; w < 8; ++w) {
            wordBase[w] = count;
            count += bitCount(m.getValueMask().template getWord<std::uint64_t>(w));
        }
    }
    /// The entry of band voxel `n` (which must be on in the mask).
    std::size_t at(openvdb::Index n) const
    {
        const std::uint64_t word = mask->getValueMask().template getWord<std::uint64_t>(int(n >> 6));
        const std::uint64_t below = word & ((std::uint64_t(1) << (n & 63)) - 1);
        return first + wordBase[n >> 6] + bitCount(below);
    }
    std::size_t count() const
    {
        return wordBase[7] + bitCount(mask->getValueMask().template getWord<std::uint64_t>(7));
    }
};

class Solver
{
public:
    Solver(const std::vector<Key>& keys, const SurfaceCells& cells, const LevelSetSettings& settings)
        : mCells(cells)
        , mMagic(settings.magic)
        , mH(cells.voxelSize)
        , mReach(settings.halfWidthVoxels * cells.voxelSize)
    {
        mEvaluators.reserve(keys.size());
        for (const Key& key : keys) mEvaluators.emplace_back(key);
        mLanes.reserve(keys.size());
        for (const KeyEvaluator& key : mEvaluators) mLanes.push_back(nearTermLanesRun(key, mPath));
        mMarch.magic = mMagic;
        // As in direct rendering: no feature wider than 10⁻³ h is stepped
        // over, and the crossing is bracketed to 10⁻⁶ h.
        mMarch.minStep = 1e-3 * mH;
        mMarch.tolerance = 1e-6 * mH;
    }

    /// The nearest crossing along the gradient line of every active voxel of a mask leaf.
    void solveLeaf(const MaskLeaf& mask, VoxelFoot* feet) const
    {
        const BBoxd leafBox = mCells.box(mask.origin(), int(MaskLeaf::DIM));
        BBoxd reach = leafBox;
        reach.expand(mReach + mH);
        const std::vector<std::uint32_t> leafKeys = keysNear(mCells, mEvaluators, reach);
        // Each key's box widened by the march's reach: a voxel outside it
        // neither has the key's term nor meets it along its line.
        std::vector<BBoxd> reachOf(leafKeys.size());
        std::vector<char> everywhere(leafKeys.size()); // the reach holds the whole leaf: no test per voxel
        for (std::size_t i = 0; i < leafKeys.size(); ++i) {
            reachOf[i] = mEvaluators[leafKeys[i]].bounds();
            reachOf[i].expand(mReach);
            everywhere[i] = reachOf[i].isInside(leafBox);
        }
        // The marches' lanes, where the leaf's keys share them.
        const RoundRayLanes* rayLanes = sharedRoundRayLanes(mEvaluators, leafKeys.data(), leafKeys.size(), mPath);
        RoundRayField rayField;
        // The band voxels' centres, in offset order, padded for the lanes.
        constexpr std::size_t kVoxels = MaskLeaf::SIZE, kPadded = kVoxels + 8;
        std::array<double, kPadded> xs, ys, zs, fs{}, gxs{}, gys{}, gzs{};
        std::size_t count = 0;
        for (auto it = mask.cbeginValueOn(); it; ++it, ++count) {
            const Coord ijk = it.getCoord();
            const Vec3d x = Vec3d(ijk.x(), ijk.y(), ijk.z()) * mH;
            xs[count] = x[0];
            ys[count] = x[1];
            zs[count] = x[2];
        }
        if (count == 0) return;
        for (std::size_t p = count; p < kPadded; ++p) xs[p] = xs[0], ys[p] = ys[0], zs[p] = zs[0];
        // F and ∇F at every voxel, key after key, each voxel's sums in key
        // order as a loop over its keys would make them; which keys each
        // voxel's line may meet; where a gradient is undefined.
        using Bits = std::array<std::uint64_t, kVoxels / 64>;
        std::vector<Bits> reaches(leafKeys.size(), Bits{});
        Bits undefined{};
        const NearTermSums sums{count, xs.data(), ys.data(), zs.data(), fs.data(), gxs.data(), gys.data(), gzs.data()};
        for (std::size_t i = 0; i < leafKeys.size(); ++i) {
            const KeyEvaluator& key = mEvaluators[leafKeys[i]];
            if (mLanes[leafKeys[i]]) {
                addNearTerms(key, reachOf[i], everywhere[i], mReach, sums, reaches[i].data(), undefined.data(), mPath);
                continue;
            }
            for (std::size_t p = 0; p < count; ++p) {
                const Vec3d x(xs[p], ys[p], zs[p]);
                if (!everywhere[i] && !reachOf[i].isInside(x)) continue;
                const Vec3d t = key.gaugeCoordinates(x);
                if (!key.mayReachWithin(t, mReach)) continue;
                reaches[i][p >> 6] |= std::uint64_t(1) << (p & 63);
                double v;
                Vec3d dv(0.0); // set unless the gradient is undefined
                if (!key.valueAndGradientAt(t, v, dv)) undefined[p >> 6] |= std::uint64_t(1) << (p & 63);
                fs[p] += v;
                gxs[p] += dv[0];
                gys[p] += dv[1];
                gzs[p] += dv[2];
            }
        }
        // Then 64 voxels at a time: each one's line towards the surface,
        // every key's gauge line along each of those lines (key after key,
        // in lanes where they run), and each voxel's march over its keys.
        constexpr std::size_t kChunk = 64;
        std::array<double, kChunk + 8> ux{}, uy{}, uz{}, gaps, slopes;
        std::vector<RayKey> lines(leafKeys.size() * kChunk);
        std::vector<std::uint64_t> fits(leafKeys.size());
        std::vector<std::uint32_t> near;
        std::vector<const RayKey*> active(kChunk * leafKeys.size()); // each voxel's keys, leafKeys.size() apart
        const auto nearOf = [&](std::size_t p) -> const std::vector<std::uint32_t>& {
            near.clear();
            for (std::size_t i = 0; i < leafKeys.size(); ++i) {
                if (reaches[i][p >> 6] >> (p & 63) & 1u) near.push_back(leafKeys[i]);
            }
            return near;
        };
        for (std::size_t begin = 0; begin < count; begin += kChunk) {
            const std::size_t size = std::min(kChunk, count - begin);
            std::uint64_t marching = 0;
            for (std::size_t c = 0; c < size; ++c) {
                const std::size_t p = begin + c;
                VoxelFoot& foot = feet[p]; // band voxels come in offset order
                foot = VoxelFoot();
                const double f = fs[p];
                Vec3d g(gxs[p], gys[p], gzs[p]);
                const bool defined = !(undefined[p >> 6] >> (p & 63) & 1u);
                foot.inside = f > mMagic;
                if (f == mMagic) {
                    foot.offset = openvdb::Vec3f(0.0f);
                    continue;
                }
                if (!defined || !(g.lengthSqr() > 0.0)) g = centralDifference(nearOf(p), Vec3d(xs[p], ys[p], zs[p]));
                const double slope = g.length();                       // the rate F approaches M along the line
                if (!(slope > 0.0) || !std::isfinite(slope)) continue; // no way down: no crossing found here
                // Towards the surface: down the gradient from inside, up it from outside.
                const Vec3d direction = g * ((foot.inside ? -1.0 : 1.0) / slope);
                ux[c] = direction[0], uy[c] = direction[1], uz[c] = direction[2];
                gaps[c] = std::abs(f - mMagic);
                slopes[c] = slope;
                marching |= std::uint64_t(1) << c;
            }
            if (!marching) continue;
            for (std::size_t i = 0; i < leafKeys.size(); ++i) {
                // begin is a multiple of 64: the chunk is one word of the bits.
                const std::uint64_t wanted = reaches[i][begin / 64] & marching;
                fits[i] = 0;
                if (!wanted) continue;
                const KeyEvaluator& key = mEvaluators[leafKeys[i]];
                RayKey* keyLines = &lines[i * kChunk];
                if (mLanes[leafKeys[i]]) {
                    addNearLines(key, size, wanted, &xs[begin], &ys[begin], &zs[begin], ux.data(), uy.data(), uz.data(),
                                 keyLines, fits[i], mPath);
                } else {
                    for (std::uint64_t w = wanted; w; w &= w - 1) {
                        const int c = __builtin_ctzll(w);
                        const std::size_t p = begin + std::size_t(c);
                        keyLines[c].key = &key;
                        if (key.gaugeLine(Vec3d(xs[p], ys[p], zs[p]), Vec3d(ux[c], uy[c], uz[c]), keyLines[c].line))
                            fits[i] |= std::uint64_t(1) << c;
                    }
                }
            }
            // Each voxel's keys whose lines meet [0, reach], in key order,
            // gathered key by key over the set bits (a key meets few of a
            // chunk's lines, and a leaf has hundreds of particles).
            std::array<std::uint32_t, kChunk> used{};
            for (std::size_t i = 0; i < leafKeys.size(); ++i) {
                for (std::uint64_t w = fits[i]; w; w &= w - 1) {
                    const std::size_t c = std::size_t(__builtin_ctzll(w));
                    const RayKey& line = lines[i * kChunk + c];
                    if (line.line.k1 < 0.0 || line.line.k0 > mReach) continue;
                    active[c * leafKeys.size() + used[c]++] = &line;
                }
            }
            for (std::uint64_t w = marching; w; w &= w - 1) {
                const int c = __builtin_ctzll(w);
                const RayKey* const* mine = &active[std::size_t(c) * leafKeys.size()];
                VoxelFoot& foot = feet[begin + std::size_t(c)];
                RoundRayField* lanes = nullptr;
                if (rayLanes && used[c] >= kRayLaneKeys) {
                    rayField.assign(*rayLanes, mine, used[c]);
                    lanes = &rayField;
                }
                const std::optional<double> s =
                    marchAlong(mine, used[c], mReach, foot.inside, gaps[c], slopes[c], lanes);
                if (!s) continue;
                foot.offset = openvdb::Vec3f(Vec3d(ux[c], uy[c], uz[c]) * *s);
            }
        }
    }

    /// The crossing of F = M on the voxel edge from x towards x + h·direction
    /// (a unit axis), for a voxel on the `inside` side; nothing if F stays
    /// on that side along it.
    std::optional<Vec3d> edgeCrossing(const Vec3d& x, const Vec3d& direction, bool inside) const
    {
        BBoxd box(x, x);
        box.expand(x + direction * mH);
        const std::vector<std::uint32_t> near = keysNear(mCells, mEvaluators, box);
        std::vector<RayKey> lineKeys(near.size());
        std::vector<const RayKey*> active(near.size());
        const std::optional<double> s = crossingAlong(near, x, direction, mH, inside, lineKeys, active);
        if (!s) return std::nullopt;
        return x + direction * *s;
    }

private:
    /// The first crossing of F = M along x + s·direction, s in [0, length],
    /// from the `inside` side, marched with segment bounds so that no
    /// crossing is stepped over. The key buffers are the caller's.
    std::optional<double> crossingAlong(const std::vector<std::uint32_t>& near, const Vec3d& x, const Vec3d& direction,
                                        double length, bool inside, std::vector<RayKey>& lineKeys,
                                        std::vector<const RayKey*>& active) const
    {
        std::uint32_t count = 0;
        for (std::size_t i = 0; i < near.size(); ++i) {
            lineKeys[i].key = &mEvaluators[near[i]];
            if (!mEvaluators[near[i]].gaugeLine(x, direction, lineKeys[i].line)) continue;
            if (lineKeys[i].line.k1 < 0.0 || lineKeys[i].line.k0 > length) continue;
            active[count++] = &lineKeys[i];
        }
        return marchAlong(active.data(), count, length, inside);
    }

    /// The march of crossingAlong over the keys' lines that meet [0, length].
    /// With a `slope` > 0, F at the line's start is `gap` from M and
    /// approaches it at that rate, and newtonCrossing tries first. Inlined: called out of line from solveLeaf's voxel loop it cost about
    /// 5% more of a level set's samples.
    /// With `lanes`, holding the same keys' lines, the march runs there (the
    /// same bits, in vector lanes).
    [[gnu::always_inline]] std::optional<double> marchAlong(const RayKey* const* active, std::uint32_t count,
                                                            double length, bool inside, double gap = 0.0,
                                                            double slope = 0.0, RoundRayField* lanes = nullptr) const
    {
        const auto march = [&](const auto& field, const MarchSettings& settings) {
            std::optional<double> start; // F at x, where the caller found it: gap short of M
            if (slope > 0.0) {
                if (const std::optional<double> s = newtonCrossing(field, gap, slope, length, settings)) return s;
                start = settings.magic - gap;
            }
            return firstCrossing(field, 0.0, length, settings, CrossingQuery::First, start);
        };
        MarchSettings negated = mMarch;
        negated.magic = -mMagic;
        if (lanes) {
            return inside ? march(NegatedField{*lanes}, negated) : march(*lanes, mMarch);
        }
        const RayField line(active, count);
        return inside ? march(NegatedField{line}, negated) : march(line, mMarch);
    }

    Vec3d centralDifference(const std::vector<std::uint32_t>& near, const Vec3d& x) const
    {
        const double step = 0.1 * mH;
        Vec3d d;
        for (int a = 0; a < 3; ++a) {
            Vec3d offset(0.0);
            offset[a] = step;
            double plus = 0.0, minus = 0.0;
            for (const std::uint32_t k : near) {
                plus += mEvaluators[k].value(x + offset);
                minus += mEvaluators[k].value(x - offset);
            }
            d[a] = (plus - minus) / (2.0 * step);
        }
        return d;
    }

    const SurfaceCells& mCells;
    std::vector<KeyEvaluator> mEvaluators;
    SimdPath mPath = simdPath();
    std::vector<char> mLanes; // whether addNearTerms runs each key
    double mMagic, mH, mReach;
    MarchSettings mMarch;
};

/// The band's voxels: the crossing voxels and everything within halfWidth
/// voxels of them, leaf by leaf in origin order, an entry per voxel, and
/// each leaf's 27 neighbours (itself included), looked up once for all the
/// passes that read them.
class BandVoxels
{
public:
    static constexpr std::uint32_t kNoLeaf = ~std::uint32_t(0);
    static constexpr int kDim = int(MaskLeaf::DIM);
    static constexpr int kPadded = kDim + 2;
    static constexpr int kPaddedSize = kPadded * kPadded * kPadded;

    BandVoxels(const openvdb::FloatGrid& band, float magic, double halfWidthVoxels)
    {
        mMask = crossingVoxels(band, magic);
        openvdb::tools::dilateActiveValues(*mMask, int(std::ceil(halfWidthVoxels)), openvdb::tools::NN_FACE_EDGE_VERTEX,
                                           openvdb::tools::IGNORE_TILES);
        mMask->getNodes(masks);
        std::sort(masks.begin(), masks.end(),
                  [](const MaskLeaf* a, const MaskLeaf* b) { return a->origin() < b->origin(); });
        records.resize(masks.size());
        for (std::size_t i = 0; i < masks.size(); ++i) {
            records[i].index(*masks[i], entries);
            entries += records[i].count();
        }
        index.reserve(records.size());
        for (std::size_t i = 0; i < records.size(); ++i) index.emplace(records[i].origin, i);
        neighbours.resize(records.size());
        tbb::parallel_for(std::size_t(0), records.size(), [&](std::size_t i) {
            for (int n = 0; n < 27; ++n) {
                const auto it = index.find(records[i].origin + shiftOf(n));
                neighbours[i][n] = it == index.end() ? kNoLeaf : std::uint32_t(it->second);
            }
        });
    }

    static constexpr int kSelf = 13; // shiftOf(13) = (0, 0, 0)
    static Coord shiftOf(int n) { return Coord((n % 3 - 1) * kDim, (n / 3 % 3 - 1) * kDim, (n / 9 - 1) * kDim); }
    /// The place of a local coordinate in [-1, dim]³ in a gathered block.
    static int padded(const Coord& local)
    {
        return ((local.x() + 1) * kPadded + local.y() + 1) * kPadded + local.z() + 1;
    }

    /// Leaf i's values and its one-voxel shell, `of(entry)` read for each
    /// band voxel, `fill` where there is none.
    template <typename Of, typename T> std::array<T, kPaddedSize> gather(std::size_t i, Of&& of, T fill) const
    {
        std::array<T, kPaddedSize> out;
        out.fill(fill);
        {
            // The leaf itself: its band voxels' entries run on in offset order.
            const LeafRecord& r = records[i];
            std::size_t entry = r.first;
            for (auto it = r.mask->cbeginValueOn(); it; ++it) {
                out[padded(MaskLeaf::offsetToLocalCoord(it.pos()))] = of(entry++);
            }
        }
        for (int n = 0; n < 27; ++n) {
            const std::uint32_t other = neighbours[i][n];
            if (other == kNoLeaf || n == kSelf) continue;
            const Coord shift = shiftOf(n);
            const LeafRecord& r = records[other];
            // The part of that leaf within one voxel of this one.
            int lo[3], hi[3];
            for (int a = 0; a < 3; ++a) {
                lo[a] = shift[a] < 0 ? kDim - 1 : 0;
                hi[a] = shift[a] > 0 ? 0 : kDim - 1;
            }
            for (int x = lo[0]; x <= hi[0]; ++x)
                for (int y = lo[1]; y <= hi[1]; ++y)
                    for (int z = lo[2]; z <= hi[2]; ++z) {
                        const openvdb::Index offset = MaskLeaf::coordToOffset(Coord(x, y, z));
                        if (!r.mask->isValueOn(offset)) continue;
                        out[padded(Coord(x, y, z) + shift)] = of(r.at(offset));
                    }
        }
        return out;
    }

    std::vector<const MaskLeaf*> masks;
    std::vector<LeafRecord> records;
    std::size_t entries = 0;
    std::unordered_map<Coord, std::size_t> index; // leaf origin → its record
    std::vector<std::array<std::uint32_t, 27>> neighbours;

private:
    MaskTree::Ptr mMask;
};

/// Each band voxel's own crossing along its gradient line.
std::vector<VoxelFoot> solveFeet(const BandVoxels& voxels, const Solver& solver, const RunSettings& run)
{
    std::vector<VoxelFoot> feet(voxels.entries);
    constexpr std::size_t kBatch = 2048; // leaves between progress reports
    const std::size_t leafCount = voxels.masks.size();
    for (std::size_t begin = 0; begin < leafCount; begin += kBatch) {
        const std::size_t end = std::min(leafCount, begin + kBatch);
        tbb::parallel_for(begin, end,
                          [&](std::size_t i) { solver.solveLeaf(*voxels.masks[i], &feet[voxels.records[i].first]); });
        run.report("level set", 0.8 * double(end) / double(leafCount));
    }
    return feet;
}

/// nearest[z] = min(nearest[z], |s + c_z|²) along a row of a leaf, c_z's
/// coordinates in three arrays: two voxels at a time in SSE2, which every
/// x86-64 has, with the scalar loop's operations in its order.
inline void takeNearer(double* nearest, const double* cx, const double* cy, const double* cz, double sx, double sy,
                       double sz)
{
    constexpr int kRow = int(MaskLeaf::DIM);
#if defined(__x86_64__)
    using lanes::D2;
    for (int z = 0; z < kRow; z += D2::kWidth) {
        const D2 px = sx + D2::load(cx + z), py = sy + D2::load(cy + z), pz = sz + D2::load(cz + z);
        const D2 squared = px * px + py * py + pz * pz;
        const D2 least = D2::load(nearest + z);
        select(squared < least, squared, least).store(nearest + z); // std::min(least, squared)
    }
#else
    for (int z = 0; z < kRow; ++z) {
        const double px = sx + cx[z], py = sy + cy[z], pz = sz + cz[z];
        nearest[z] = std::min(nearest[z], px * px + py * py + pz * pz);
    }
#endif
}

/// Bit z set where voxel z of a row of 8 lies across the surface from its
/// neighbour (sides: 0 not a band voxel, 1 outside, 2 inside) and their two
/// distances add up to more than `room`: then the crossing on their edge may
/// be nearer than either's. Without a branch per voxel, which the signs
/// changing along the row would mispredict.
inline unsigned rowEdgesToSolve(const std::uint8_t* side, const std::uint8_t* otherSide, const double* distance,
                                const double* otherDistance, double room)
{
    constexpr int kRow = int(MaskLeaf::DIM);
#if defined(__x86_64__)
    using lanes::D2;
    const __m128i own = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(side));
    const __m128i other = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(otherSide));
    const __m128i same = _mm_or_si128(_mm_cmpeq_epi8(other, _mm_setzero_si128()), _mm_cmpeq_epi8(other, own));
    const unsigned across = ~unsigned(_mm_movemask_epi8(same)) & 0xffu;
    unsigned close = 0;
    for (int z = 0; z < kRow; z += D2::kWidth) {
        const D2 sum = D2::load(distance + z) + D2::load(otherDistance + z);
        close |= bits(sum <= room) << z;
    }
    return across & ~close;
#else
    unsigned open = 0;
    for (int z = 0; z < kRow; ++z) {
        const bool across = otherSide[z] != 0 && otherSide[z] != side[z];
        if (across && !(distance[z] + otherDistance[z] <= room)) open |= 1u << z;
    }
    return open;
#endif
}

/// Every crossing is a surface point: each voxel takes the nearest of its
/// own and its 26 neighbours'. A voxel and its face neighbour across the
/// surface are together at most h from it (the crossing on their edge);
/// where their distances say more, that crossing is found and taken too.
/// Reads only the feet of the pass before, so nothing depends on the order
/// of the work.
std::vector<float> nearestCrossings(const BandVoxels& voxels, const std::vector<VoxelFoot>& feet, const Solver& solver,
                                    double h)
{
    using V = BandVoxels;
    const auto centre = [h](const Coord& ijk) { return Vec3d(ijk.x(), ijk.y(), ijk.z()) * h; };
    std::vector<float> distances(voxels.entries);
    tbb::parallel_for(std::size_t(0), voxels.records.size(), [&](std::size_t i) {
        const LeafRecord& record = voxels.records[i];
        // The leaf's and its shell's feet (none where not a band voxel), as
        // arrays over the padded block: the crossings' offsets in double, one
        // array per axis and +∞ where none is known (its distance is then +∞,
        // never the least), so the 27 neighbours of a row's 8 voxels are 8
        // neighbouring values (takeNearer); and each voxel's distance and
        // side (0 not a band voxel, 1 outside, 2 inside), read by up to 7
        // voxels and found once.
        const auto near = voxels.gather(
            i, [&](std::size_t entry) { return &feet[entry]; }, static_cast<const VoxelFoot*>(nullptr));
        std::array<double, V::kPaddedSize> crossing[3], distance;
        std::array<std::uint8_t, V::kPaddedSize> side;
        for (int p = 0; p < V::kPaddedSize; ++p) {
            const VoxelFoot& foot = near[p] ? *near[p] : VoxelFoot();
            for (int a = 0; a < 3; ++a) crossing[a][p] = foot.found() ? double(foot.offset[a]) : INFINITY;
            distance[p] = foot.distance();
            side[p] = near[p] ? (foot.inside ? 2 : 1) : 0;
        }
        // The crossings on the voxel's edges to its face neighbours across
        // the surface, where their two distances leave room for a nearer one.
        // `open[f]` has bit z set where voxel z of the row needs the edge
        // towards face neighbour f (rowEdgesToSolve).
        const auto faceCrossings = [&](const Coord& local, double nearest, const unsigned* open) {
            const bool inside = side[V::padded(local)] == 2;
            const Vec3d x = centre(local + record.origin);
            for (int f = 0; f < 6; ++f) {
                if (!(open[f] >> local.z() & 1u)) continue;
                Vec3d direction(0.0);
                direction[f / 2] = f % 2 ? 1.0 : -1.0;
                if (const std::optional<Vec3d> c = solver.edgeCrossing(x, direction, inside)) {
                    nearest = std::min(nearest, (*c - x).length());
                }
            }
            return nearest;
        };
        // The face neighbours in padded offsets: -x, +x, -y, +y, -z, +z.
        constexpr int kFaceStep[6] = {
            -V::kPadded * V::kPadded, V::kPadded * V::kPadded, -V::kPadded, V::kPadded, -1, 1};
        const double room = h * (1.0 + 1e-9);
        const auto& bandMask = record.mask->getValueMask();
        std::size_t entry = record.first; // band voxels come in offset order
        for (int x = 0; x < V::kDim; ++x)
            for (int y = 0; y < V::kDim; ++y) {
                const std::uint8_t rowBits = bandMask.template getWord<std::uint8_t>(x * V::kDim + y);
                if (rowBits == 0) continue;
                double nearest[V::kDim];
                for (int z = 0; z < V::kDim; ++z) {
                    const double own = distance[V::padded(Coord(x, y, z))];
                    nearest[z] = own * own;
                }
                for (int dx = -1; dx <= 1; ++dx)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dz = -1; dz <= 1; ++dz) {
                            // The neighbour's crossing seen from each voxel's centre.
                            const double sx = dx * h, sy = dy * h, sz = dz * h;
                            const int from = V::padded(Coord(x + dx, y + dy, dz));
                            takeNearer(nearest, &crossing[0][from], &crossing[1][from], &crossing[2][from], sx, sy, sz);
                        }
                const int row = V::padded(Coord(x, y, 0));
                unsigned open[6], anyOpen = 0;
                for (int f = 0; f < 6; ++f) {
                    const int other = row + kFaceStep[f];
                    open[f] =
                        rowEdgesToSolve(&side[row], &side[other], &distance[row], &distance[other], room) & rowBits;
                    anyOpen |= open[f];
                }
                for (int z = 0; z < V::kDim; ++z) {
                    if (!(rowBits >> z & 1u)) continue;
                    const double own = std::sqrt(nearest[z]);
                    distances[entry] = float(anyOpen >> z & 1u ? faceCrossings(Coord(x, y, z), own, open) : own);
                    ++entry;
                }
            }
    });
    return distances;
}

/// Distance grows no faster than the step: d(x) ≤ d(y) + |x - y| holds for
/// the true distance, so taking it never goes below it. Face neighbours,
/// twice: what a bent gradient line left too long.
void chamfer(const BandVoxels& voxels, double h, std::vector<float>& distances)
{
    using V = BandVoxels;
    constexpr int kChamferPasses = 2;
    std::vector<float> next(voxels.entries);
    for (int pass = 0; pass < kChamferPasses; ++pass) {
        tbb::parallel_for(std::size_t(0), voxels.records.size(), [&](std::size_t i) {
            const auto around = voxels.gather(
                i, [&](std::size_t entry) { return distances[entry]; }, float(INFINITY));
            const LeafRecord& record = voxels.records[i];
            const auto& bandMask = record.mask->getValueMask();
            const float step = float(h);
            // A row of 8 at a time (vector lanes): its face neighbours are
            // the rows beside it and its own values shifted by one.
            constexpr int kRow = V::kPadded, kSlice = V::kPadded * V::kPadded;
            std::size_t entry = record.first; // band voxels come in offset order
            for (int x = 0; x < V::kDim; ++x)
                for (int y = 0; y < V::kDim; ++y) {
                    const std::uint8_t rowBits = bandMask.template getWord<std::uint8_t>(x * V::kDim + y);
                    if (rowBits == 0) continue;
                    const float* row = &around[V::padded(Coord(x, y, 0))];
                    float d[V::kDim];
                    for (int z = 0; z < V::kDim; ++z) {
                        float m = row[z];
                        m = std::min(m, row[z - kSlice] + step);
                        m = std::min(m, row[z + kSlice] + step);
                        m = std::min(m, row[z - kRow] + step);
                        m = std::min(m, row[z + kRow] + step);
                        m = std::min(m, row[z - 1] + step);
                        m = std::min(m, row[z + 1] + step);
                        d[z] = m;
                    }
                    for (int z = 0; z < V::kDim; ++z) {
                        if (rowBits >> z & 1u) next[entry++] = d[z];
                    }
                }
        });
        distances.swap(next);
    }
}

/// The level set from the band voxels' signed distances: band leaves with
/// ∓background beyond the half width, the interior cells and the band
/// field's leaves that hold no band voxel as tiles by their side.
openvdb::FloatGrid::Ptr assembleLevelSet(const BandVoxels& voxels, const BandField& band,
                                         const std::vector<float>& distances, const std::vector<std::uint8_t>& inside,
                                         float background, float magic)
{
    std::vector<std::unique_ptr<FloatLeaf>> leaves(voxels.records.size());
    tbb::parallel_for(std::size_t(0), voxels.records.size(), [&](std::size_t i) {
        const openvdb::tree::ValueAccessor<const openvdb::FloatTree> values(band.grid->tree());
        const LeafRecord& record = voxels.records[i];
        auto leaf = std::make_unique<FloatLeaf>(record.origin, background, false);
        for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
            if (!record.mask->isValueOn(n)) {
                // Outside the band: ∓ background by the side the band field says.
                const Coord ijk = leaf->offsetToGlobalCoord(n);
                leaf->setValueOff(n, !(values.getValue(ijk) < magic) ? -background : background);
                continue;
            }
            const float d = distances[record.at(n)];
            const float sign = inside[record.at(n)] ? -1.0f : 1.0f;
            if (d < background) {
                leaf->setValueOn(n, sign * d);
            } else {
                leaf->setValueOff(n, sign * background);
            }
        }
        leaves[i] = std::move(leaf);
    });

    auto grid = openvdb::FloatGrid::create(background);
    grid->setTransform(voxelTransform(band.cells.voxelSize));
    grid->setName("surface");
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    openvdb::FloatTree& tree = grid->tree();
    // Inside reads as inside: the interior cells, and the band field's
    // leaves that hold no band voxel (all of them on one side); a band leaf
    // replaces the tile it falls in.
    for (const InteriorCell& cell : band.cells.interior) fillCell(tree, cell.origin, cell.size, -background);
    for (auto it = band.grid->tree().cbeginLeaf(); it; ++it) {
        if (voxels.index.count(it->origin())) continue;
        tree.addTile(1, it->origin(), !(it->getValue(0) < magic) ? -background : background, false);
    }
    for (auto& leaf : leaves) tree.addLeaf(leaf.release());
    openvdb::tools::pruneLevelSet(tree);
    return grid;
}

} // namespace

openvdb::FloatGrid::Ptr buildLevelSet(const std::vector<Key>& keys, const BandField& band,
                                      const LevelSetSettings& settings, const RunSettings& run)
{
    run.report("level set", 0.0);
    const double h = band.cells.voxelSize;
    const float background = float(settings.halfWidthVoxels * h);
    const float magic = float(settings.magic);
    const BandVoxels voxels(*band.grid, magic, settings.halfWidthVoxels);
    const Solver solver(keys, band.cells, settings);
    std::vector<VoxelFoot> feet = solveFeet(voxels, solver, run);
    std::vector<float> distances = nearestCrossings(voxels, feet, solver, h);
    std::vector<std::uint8_t> inside(voxels.entries);
    for (std::size_t e = 0; e < voxels.entries; ++e) inside[e] = feet[e].inside;
    std::vector<VoxelFoot>().swap(feet); // the crossings are distances now
    run.report("level set", 0.9);
    chamfer(voxels, h, distances);
    openvdb::FloatGrid::Ptr grid = assembleLevelSet(voxels, band, distances, inside, background, magic);
    run.report("level set", 1.0);
    return grid;
}

} // namespace softvdb
