// The `surface` level set from the exact field: a lone sphere against its
// analytic distance, blends against a level set of a mesh four times finer,
// the sign against F - M at every voxel, and valid distances at negative keys
// and at the creases of exponents below 1.

#include "test_util.h"

#include <softvdb/core/Simd.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/field/NearTerms.h>
#include <softvdb/field/RayLanes.h>
#include <softvdb/grid/BandField.h>
#include <softvdb/grid/LevelSet.h>
#include <softvdb/grid/Mesh.h>

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

using namespace softvdb;
using namespace softvdb::test;

namespace {

openvdb::FloatGrid::Ptr levelSetOf(const std::vector<Key>& keys, double magic, double h)
{
    const BandField band = buildBandField(keys, magic, h);
    LevelSetSettings settings;
    settings.magic = magic;
    return buildLevelSet(keys, band, settings);
}

/// The reference: OpenVDB's meshToLevelSet of the mesh at h/4, exact to that
/// mesh, whose own error is a small fraction of h/4.
openvdb::FloatGrid::Ptr fineMeshLevelSet(const std::vector<Key>& keys, double magic, double h)
{
    const double fine = h / 4.0;
    const BandField band = buildBandField(keys, magic, fine);
    MeshSettings settings;
    settings.magic = magic;
    const Mesh mesh = extractMesh(*band.grid, FieldSampler(keys), settings);
    const auto xform = openvdb::math::Transform::createLinearTransform(fine);
    // Wide enough that every voxel of the coarse band (3 h) has a distance.
    return openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, mesh.points, mesh.triangles, mesh.quads, 13.0f);
}

/// Every voxel of a level set, active or not, has the sign of M − F there
/// (negative inside), F evaluated exactly; active voxels lie in the band.
void expectValidLevelSet(const openvdb::FloatGrid& ls, const std::vector<Key>& keys, double magic,
                         const std::string& what)
{
    const double h = ls.voxelSize()[0];
    const float background = ls.background();
    EXPECT_FLOAT_EQ(background, float(3.0 * h)) << what;
    EXPECT_EQ(ls.getGridClass(), openvdb::GRID_LEVEL_SET) << what;
    std::size_t wrong = 0, voxels = 0, outOfBand = 0;
    for (auto it = ls.cbeginValueAll(); it; ++it) {
        if (!it.isVoxelValue()) continue;
        const Vec3d x = ls.indexToWorld(it.getCoord());
        const double f = bruteForceField(keys, x);
        ++voxels;
        if (f == magic) continue;
        if ((*it < 0.0f) != (f > magic)) ++wrong;
        if (it.isValueOn() && std::abs(*it) >= background) ++outOfBand;
    }
    EXPECT_GT(voxels, 0u) << what;
    EXPECT_EQ(wrong, 0u) << what << ": voxels whose sign disagrees with F - M";
    EXPECT_EQ(outOfBand, 0u) << what;
    // Inside tiles read as inside too: a point deep inside the first key.
    if (keys.front().sign > 0 && bruteForceField(keys, keys.front().center) > magic + 0.2) {
        EXPECT_LT(ls.tree().getValue(ls.transform().worldToIndexNodeCentered(keys.front().center)), 0.0f) << what;
    }
}

/// Distances are distances: neighbouring voxels differ by at most their spacing.
void expectLipschitz(const openvdb::FloatGrid& ls, const std::string& what)
{
    const double h = ls.voxelSize()[0];
    auto acc = ls.getConstAccessor();
    std::size_t steep = 0, pairs = 0, opposite = 0;
    double worst = 0.0;
    for (auto it = ls.cbeginValueOn(); it; ++it) {
        for (int axis = 0; axis < 3; ++axis) {
            openvdb::Coord next = it.getCoord();
            next[axis] += 1;
            float v;
            if (!acc.probeValue(next, v)) continue;
            ++pairs;
            worst = std::max(worst, std::abs(v - *it) / h);
            if (std::abs(v - *it) > 1.01 * h) {
                ++steep;
                if ((v < 0) != (*it < 0)) ++opposite;
            }
        }
    }
    EXPECT_GT(pairs, 0u) << what;
    EXPECT_EQ(steep, 0u) << what << ": " << steep << " of " << pairs << " neighbour pairs change faster than 1 ("
                         << opposite << " across the surface), worst " << worst;
}

} // namespace

TEST(LevelSet, LoneSphereMatchesItsAnalyticDistance)
{
    // Surface radius ρ = g*·R = 5 (Wyvill, K(1/4) = 1/2): d(x) = |x - c| - ρ.
    for (double h : {0.25, 0.13}) {
        Key key = lone(Shape::Sphere, KernelType::Wyvill);
        key.center = Vec3d(0.3, -0.2, 0.11); // off the lattice
        const auto ls = levelSetOf({key}, 0.5, h);
        double worst = 0.0;
        std::size_t active = 0;
        for (auto it = ls->cbeginValueOn(); it; ++it) {
            const Vec3d x = ls->indexToWorld(it.getCoord());
            worst = std::max(worst, std::abs(*it - ((x - key.center).length() - 5.0)));
            ++active;
        }
        EXPECT_LT(worst, 0.01 * h) << "h = " << h;
        std::printf("sphere at h = %g: worst |d - (|x - c| - 5)| = %.2e h over %zu voxels\n", h, worst / h, active);
        // Every voxel within the band is in it.
        std::size_t missing = 0;
        for (auto it = ls->cbeginValueOff(); it; ++it) {
            if (!it.isVoxelValue()) continue;
            const Vec3d x = ls->indexToWorld(it.getCoord());
            if (std::abs((x - key.center).length() - 5.0) < 2.99 * h) ++missing;
        }
        EXPECT_EQ(missing, 0u) << "h = " << h;
        // A shell of area 4πρ² and thickness 6h.
        EXPECT_NEAR(double(active), 4.0 * M_PI * 25.0 * 6.0 * h / (h * h * h),
                    0.05 * 4.0 * M_PI * 25.0 * 6.0 / (h * h));
        expectValidLevelSet(*ls, {key}, 0.5, "sphere");
    }
}

TEST(LevelSet, BlendsMatchAFineMeshLevelSet)
{
    // Against meshToLevelSet of a mesh at h/4: within 0.05 h on average.
    const double h = 0.6;
    const std::vector<std::pair<std::string, std::vector<Key>>> cases = {
        {"chapter-6 pair, cylinder positive", chapterSixPair(1.0)},
        {"chapter-6 pair, cylinder negative", chapterSixPair(-1.0)},
        {"mixed scene", mixedScene()},
    };
    for (const auto& [what, keys] : cases) {
        const auto ls = levelSetOf(keys, 0.5, h);
        const auto reference = fineMeshLevelSet(keys, 0.5, h);
        const openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sample(*reference);
        double sum = 0.0;
        std::size_t count = 0;
        for (auto it = ls->cbeginValueOn(); it; ++it) {
            const Vec3d x = ls->indexToWorld(it.getCoord());
            sum += std::abs(double(*it) - sample.wsSample(x));
            ++count;
        }
        ASSERT_GT(count, 1000u) << what;
        std::printf("%s: mean |d - fine mesh level set| = %.4f h over %zu voxels\n", what.c_str(), sum / count / h,
                    count);
        EXPECT_LT(sum / double(count), 0.05 * h) << what << ": mean |difference| " << sum / count / h << " h";
        expectValidLevelSet(*ls, keys, 0.5, what);
        expectLipschitz(*ls, what);
    }
}

TEST(LevelSet, NegativeKeysAndCreasesGiveValidDistances)
{
    // A carved superellipsoid, and the creases of exponents below 1 (n = 0.8
    // and an algebraic exponent 0.5), where the gradient is undefined.
    Key body = lone(Shape::Superellipsoid, KernelType::Quartic, 3.0);
    Key carve = lone(Shape::Sphere, KernelType::Wyvill);
    carve.center = Vec3d(6.0, 4.0, 0.0);
    carve.sign = -1.0;
    Key star = lone(Shape::Superellipsoid, KernelType::Quartic, 0.8);
    Key algebraic = lone(Shape::Algebraic, KernelType::Quartic);
    algebraic.exponents = Vec3d(2.0, 2.0, 0.5);
    const std::vector<std::pair<std::string, std::vector<Key>>> cases = {
        {"negative key", {body, carve}}, {"n = 0.8", {star}}, {"algebraic (2, 2, 0.5)", {algebraic}}};
    for (const auto& [what, keys] : cases) {
        const auto ls = levelSetOf(keys, 0.5, 0.3);
        EXPECT_GT(ls->activeVoxelCount(), 1000u) << what;
        expectValidLevelSet(*ls, keys, 0.5, what);
        expectLipschitz(*ls, what);
    }
}

TEST(LevelSet, IdenticalAtOneAndTwoThreads)
{
    const std::vector<Key> keys = mixedScene();
    openvdb::FloatGrid::Ptr one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = levelSetOf(keys, 0.5, 0.3);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = levelSetOf(keys, 0.5, 0.3);
    }
    ASSERT_EQ(one->activeVoxelCount(), two->activeVoxelCount());
    auto acc = two->getConstAccessor();
    std::size_t differ = 0;
    for (auto it = one->cbeginValueAll(); it; ++it) {
        if (it.isVoxelValue() && acc.getValue(it.getCoord()) != *it) ++differ;
    }
    EXPECT_EQ(differ, 0u);
}

TEST(LevelSet, RayLanesAreRayFieldBitForBit)
{
    // The march's field along a voxel's line: RoundRayField against
    // RayField, value and bound (with and without the slope), on lines
    // through round keys of every kernel, both signs and several weights,
    // turned. Parameters at each key's vertex and the ends of its support,
    // segments inside, across, clipped by and outside the supports, and key
    // counts that leave a part-full vector.
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.3, 1.5), angle(-180.0, 180.0), weight(0.1, 2.0);
    for (const KernelType kernel : allKernels()) {
        for (const std::size_t wanted : {std::size_t(1), std::size_t(5), std::size_t(37)}) {
            std::vector<KeyEvaluator> keys;
            const Vec3d origin(unit(rng), unit(rng), unit(rng));
            const Vec3d direction = Vec3d(unit(rng), unit(rng), unit(rng)).unit();
            while (keys.size() < wanted) {
                const Shape shape = keys.size() % 2 ? Shape::Superellipsoid : Shape::Sphere;
                Key key = lone(shape, kernel, 2.0);
                key.center = origin + direction * (3.0 * unit(rng)) + Vec3d(unit(rng), unit(rng), unit(rng)) * 0.5;
                key.axes = shape == Shape::Sphere ? Vec3d(size(rng)) : Vec3d(size(rng), size(rng), size(rng));
                key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
                key.sign = keys.size() % 3 == 2 ? -1.0 : 1.0;
                key.weight = weight(rng);
                keys.emplace_back(key);
            }
            std::vector<RayKey> lines;
            std::vector<double> ends{0.0, -4.0, 4.0};
            for (const KeyEvaluator& key : keys) {
                if (const std::optional<RayKey> line = rayKey(key, origin, direction)) {
                    lines.push_back(*line);
                    ends.insert(ends.end(),
                                {line->line.k0, line->line.k1, line->line.kv, 0.5 * (line->line.k0 + line->line.kv)});
                }
            }
            ASSERT_GE(lines.size(), wanted / 2) << "the keys should mostly lie on the line";
            std::vector<const RayKey*> active;
            for (const RayKey& line : lines) active.push_back(&line);
            const RayField scalar(active.data(), std::uint32_t(active.size()));
            for (int i = 0; i < 40; ++i) ends.push_back(4.0 * unit(rng));
            for (const SimdPath path : {SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
                if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) continue;
                const RoundRayLanes* lanes = roundRayLanes(kernel, path);
                ASSERT_NE(lanes, nullptr) << kernelName(kernel);
                RoundRayField field;
                field.assign(*lanes, active.data(), std::uint32_t(active.size()));
                const std::string where = std::string(simdPathName(path)) + ", " + std::string(kernelName(kernel))
                    + ", " + std::to_string(active.size()) + " keys";
                int inside = 0, sloped = 0;
                for (std::size_t i = 0; i < ends.size(); ++i) {
                    const double a = ends[i], value = scalar.value(a), lane = field.value(a);
                    inside += value != 0.0;
                    EXPECT_EQ(0, std::memcmp(&value, &lane, sizeof value)) << where << " at " << a;
                    for (std::size_t j = 0; j < ends.size(); j += 3) {
                        const double b = std::max(a, ends[j]);
                        const SegmentBound s = scalar.bound<true>(a, b), l = field.bound<true>(a, b);
                        sloped += s.slopeHigh != 0.0;
                        EXPECT_EQ(0, std::memcmp(&s, &l, sizeof s)) << where << " on " << a << ", " << b;
                        const SegmentBound s0 = scalar.bound<false>(a, b), l0 = field.bound<false>(a, b);
                        EXPECT_EQ(0, std::memcmp(&s0, &l0, sizeof s0)) << where << " on " << a << ", " << b;
                    }
                }
                EXPECT_GE(inside, int(lines.size())) << where;
                EXPECT_GT(sloped, 0) << where;
            }
            EXPECT_EQ(roundRayLanes(kernel, SimdPath::Scalar), nullptr);
        }
    }
}

TEST(LevelSet, NearTermsAndLinesInLanesAreTheScalarLoopBitForBit)
{
    // The level set's first pass over a leaf's voxels, key after key: which
    // voxels each key may reach, and F and its gradient summed in key
    // order. Round keys of every kernel, both signs, turned; points around
    // each (its centre, the edge of its reach where the square root decides,
    // outside its box), with counts that leave a part-full vector.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.5, 3.0), angle(-180.0, 180.0);
    std::vector<KeyEvaluator> keys;
    for (const KernelType kernel : allKernels()) {
        for (const Shape shape : {Shape::Sphere, Shape::Superellipsoid}) {
            for (const double sign : {1.0, -1.0}) {
                Key key = lone(shape, kernel, 2.0);
                key.center = Vec3d(unit(rng), unit(rng), unit(rng));
                key.axes = shape == Shape::Sphere ? Vec3d(size(rng)) : Vec3d(size(rng), size(rng), size(rng));
                key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
                key.sign = sign;
                key.weight = 0.75;
                keys.emplace_back(key);
            }
        }
    }
    const double radius = 0.375;
    constexpr std::size_t kPoints = 203, kPadded = kPoints + 8;
    for (const KeyEvaluator& key : keys) {
        std::vector<double> x(kPadded), y(kPadded), z(kPadded);
        const Vec3d& inverse = key.inverseAxes();
        const double spread = 1.25 * (1.0 / std::min({inverse[0], inverse[1], inverse[2]}) + radius);
        for (std::size_t p = 0; p < kPadded; ++p) {
            x[p] = key.center()[0] + spread * unit(rng);
            y[p] = key.center()[1] + spread * unit(rng);
            z[p] = key.center()[2] + spread * unit(rng);
        }
        x[3] = key.center()[0], y[3] = key.center()[1], z[3] = key.center()[2];
        // On the ball |t| = 1 + reach/a (a the least axis) along a diagonal of
        // the key's frame, where the square root decides, and a hair either
        // side: d = Σ t_i · G_i / |G_i|² for G's orthogonal rows G_i.
        const Mat3d& g = key.gaugeFromWorld();
        const Vec3d& inverse2 = key.inverseAxes();
        const double reachT = radius * std::max({inverse2[0], inverse2[1], inverse2[2]});
        for (int j = 0; j < 3; ++j) {
            const double ti = (1.0 + reachT) * (1.0 + (j - 1) * 1e-13) / std::sqrt(3.0);
            Vec3d d(0.0);
            for (int i = 0; i < 3; ++i) {
                const Vec3d row(g(i, 0), g(i, 1), g(i, 2));
                d += row * (ti / row.lengthSqr());
            }
            x[4 + j] = key.center()[0] + d[0];
            y[4 + j] = key.center()[1] + d[1];
            z[4 + j] = key.center()[2] + d[2];
        }
        BBoxd box = key.bounds();
        box.expand(radius);
        for (const bool everywhere : {false, true}) {
            for (const std::size_t count : {std::size_t(1), std::size_t(7), kPoints}) {
                // Sums that start where earlier keys left them (no −0).
                std::vector<double> f0(kPadded), gx0(kPadded), gy0(kPadded), gz0(kPadded);
                for (std::size_t p = 0; p < kPadded; ++p) {
                    f0[p] = p % 3 ? 0.0 : 0.25 * unit(rng);
                    gx0[p] = p % 3 ? 0.0 : unit(rng), gy0[p] = gx0[p] * 0.5, gz0[p] = p % 3 ? 0.0 : -gx0[p];
                }
                std::vector<double> f = f0, gx = gx0, gy = gy0, gz = gz0;
                std::uint64_t reaches[4] = {}, undefined[4] = {};
                for (std::size_t p = 0; p < count; ++p) {
                    const Vec3d point(x[p], y[p], z[p]);
                    if (!everywhere && !box.isInside(point)) continue;
                    const Vec3d t = key.gaugeCoordinates(point);
                    if (!key.mayReachWithin(t, radius)) continue;
                    reaches[p / 64] |= std::uint64_t(1) << (p % 64);
                    double v;
                    Vec3d dv(0.0);
                    if (!key.valueAndGradientAt(t, v, dv)) undefined[p / 64] |= std::uint64_t(1) << (p % 64);
                    f[p] += v;
                    gx[p] += dv[0];
                    gy[p] += dv[1];
                    gz[p] += dv[2];
                }
                int reached = 0;
                for (const std::uint64_t w : reaches) reached += __builtin_popcountll(w);
                if (count == kPoints && !everywhere) {
                    EXPECT_GT(reached, 10);
                    EXPECT_LT(reached, int(kPoints) - 10);
                }
                EXPECT_FALSE(nearTermLanesRun(key, SimdPath::Scalar));
                for (const SimdPath path : {SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
                    if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) continue;
                    ASSERT_TRUE(nearTermLanesRun(key, path));
                    std::vector<double> lf = f0, lgx = gx0, lgy = gy0, lgz = gz0;
                    std::uint64_t lReaches[4] = {}, lUndefined[4] = {};
                    const NearTermSums sums{count,     x.data(),   y.data(),   z.data(),
                                            lf.data(), lgx.data(), lgy.data(), lgz.data()};
                    addNearTerms(key, box, everywhere, radius, sums, lReaches, lUndefined, path);
                    const std::string where = std::string(simdPathName(path)) + ", "
                        + std::string(kernelName(key.falloff().kernel.type())) + ", " + std::to_string(count)
                        + " points" + (everywhere ? ", everywhere" : "");
                    EXPECT_EQ(0, std::memcmp(lReaches, reaches, sizeof reaches)) << where;
                    EXPECT_EQ(0, std::memcmp(lUndefined, undefined, sizeof undefined)) << where;
                    EXPECT_EQ(0, std::memcmp(lf.data(), f.data(), count * sizeof(double))) << where;
                    EXPECT_EQ(0, std::memcmp(lgx.data(), gx.data(), count * sizeof(double))) << where;
                    EXPECT_EQ(0, std::memcmp(lgy.data(), gy.data(), count * sizeof(double))) << where;
                    EXPECT_EQ(0, std::memcmp(lgz.data(), gz.data(), count * sizeof(double))) << where;
                }
            }
        }
    }
    // Each point's gauge line along its own direction (a zero direction at
    // one point, the key's centre at another), against gaugeLine.
    for (const KeyEvaluator& key : keys) {
        std::vector<double> x(kPadded), y(kPadded), z(kPadded), ux(kPadded), uy(kPadded), uz(kPadded);
        const Vec3d& inverse = key.inverseAxes();
        const double spread = 1.25 / std::min({inverse[0], inverse[1], inverse[2]});
        for (std::size_t p = 0; p < kPadded; ++p) {
            x[p] = key.center()[0] + spread * unit(rng);
            y[p] = key.center()[1] + spread * unit(rng);
            z[p] = key.center()[2] + spread * unit(rng);
            const Vec3d d = Vec3d(unit(rng), unit(rng), unit(rng)).unit();
            ux[p] = d[0], uy[p] = d[1], uz[p] = d[2];
        }
        ux[2] = uy[2] = uz[2] = 0.0;
        x[3] = key.center()[0], y[3] = key.center()[1], z[3] = key.center()[2];
        // 64 points a call at most; some not asked for, whose lines stay untouched.
        for (const std::size_t count : {std::size_t(1), std::size_t(7), std::size_t(64)}) {
            const std::uint64_t wanted = count == 64 ? ~std::uint64_t(0) ^ 0x00f0000000000f02ull : ~std::uint64_t(0);
            std::uint64_t fits = 0;
            std::vector<GaugeLine> want(count);
            for (std::size_t p = 0; p < count; ++p) {
                if (!(wanted >> p & 1u)) continue;
                if (key.gaugeLine(Vec3d(x[p], y[p], z[p]), Vec3d(ux[p], uy[p], uz[p]), want[p]))
                    fits |= std::uint64_t(1) << p;
            }
            if (count == 64) {
                EXPECT_GT(__builtin_popcountll(fits), 5);
                EXPECT_LT(__builtin_popcountll(fits), 50);
            }
            for (const SimdPath path : {SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
                if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) continue;
                std::vector<RayKey> got(count);
                for (RayKey& r : got) r.key = nullptr;
                std::uint64_t lFits = 0;
                addNearLines(key, count, wanted, x.data(), y.data(), z.data(), ux.data(), uy.data(), uz.data(),
                             got.data(), lFits, path);
                const std::string where = std::string(simdPathName(path)) + ", "
                    + std::string(kernelName(key.falloff().kernel.type())) + ", " + std::to_string(count) + " points";
                EXPECT_EQ(lFits, fits) << where;
                for (std::size_t p = 0; p < count; ++p) {
                    if (!(wanted >> p & 1u)) {
                        EXPECT_EQ(got[p].key, nullptr) << where << ", point " << p << " was not asked for";
                        continue;
                    }
                    if (!(fits >> p & 1u)) continue;
                    const GaugeLine& a = got[p].line;
                    const GaugeLine& b = want[p];
                    EXPECT_EQ(got[p].key, &key);
                    const double ga[11] = {a.t0[0], a.t0[1], a.t0[2], a.dt[0], a.dt[1], a.dt[2],
                                           a.k0,    a.k1,    a.a,     a.kv,    a.qv};
                    const double gb[11] = {b.t0[0], b.t0[1], b.t0[2], b.dt[0], b.dt[1], b.dt[2],
                                           b.k0,    b.k1,    b.a,     b.kv,    b.qv};
                    EXPECT_EQ(0, std::memcmp(ga, gb, sizeof ga)) << where << ", point " << p;
                }
            }
        }
    }
    // Shapes whose gauge is not Euclidean take the scalar loop.
    Key cylinder = lone(Shape::Cylinder, KernelType::Quartic, 2.0),
        star = lone(Shape::Superellipsoid, KernelType::Quartic, 3.0);
    EXPECT_FALSE(nearTermLanesRun(KeyEvaluator(cylinder), SimdPath::Sse2));
    EXPECT_FALSE(nearTermLanesRun(KeyEvaluator(star), SimdPath::Sse2));
}
