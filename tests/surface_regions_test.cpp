// Surface regions: every point of the surface lies in a region that lists
// the keys reaching it; the culling is tight;
// the result does not depend on the thread count; oversized work is refused.

#include "test_util.h"

#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/Rasterize.h>
#include <softvdb/grid/SurfaceCells.h>
#include <softvdb/render/SurfaceRegions.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace softvdb;
using namespace softvdb::test;

namespace {

/// Points on F = M: bisection of F - M along random rays from far outside
/// towards the keys' centres, where a ray starts outside and ends inside.
std::vector<Vec3d> surfacePoints(const std::vector<Key>& keys, double magic, int rays)
{
    std::mt19937 rng(3);
    std::normal_distribution<double> normal;
    std::vector<Vec3d> points;
    for (int r = 0; r < rays; ++r) {
        const Key& target = keys[r % keys.size()];
        Vec3d d(normal(rng), normal(rng), normal(rng));
        d.normalize();
        const Vec3d far = target.center + d * 60.0;
        // Dense steps find the first sign change, bisection pins it.
        const Vec3d step = (target.center - far) / 4000.0;
        Vec3d outside = far;
        for (int i = 1; i <= 4000; ++i) {
            const Vec3d p = far + step * double(i);
            if (bruteForceField(keys, p) >= magic) {
                Vec3d lo = outside, hi = p;
                for (int k = 0; k < 60; ++k) {
                    const Vec3d mid = (lo + hi) * 0.5;
                    (bruteForceField(keys, mid) >= magic ? hi : lo) = mid;
                }
                points.push_back(hi);
                break;
            }
            outside = p;
        }
    }
    return points;
}

bool contains(const BBoxd& box, const Vec3d& p)
{
    for (int a = 0; a < 3; ++a) {
        if (p[a] < box.min()[a] || p[a] > box.max()[a]) return false;
    }
    return true;
}

} // namespace

TEST(SurfaceRegions, HoldEverySurfacePoint)
{
    for (const std::vector<Key>& keys : {mixedScene(), chapterSixPair(1.0), chapterSixPair(-1.0)}) {
        const double magic = 0.5;
        RegionSettings settings;
        settings.voxelSize = 0.4;
        const SurfaceRegions regions = findSurfaceRegions(keys, magic, settings);
        ASSERT_FALSE(regions.regions.empty());
        const std::vector<Vec3d> points = surfacePoints(keys, magic, 300);
        ASSERT_GT(points.size(), 100u);
        for (const Vec3d& p : points) {
            bool held = false;
            for (const SurfaceRegion& region : regions.regions) {
                if (!contains(region.bounds, p)) continue;
                held = true;
                // Every key with a term at p is in the region's list.
                for (std::uint32_t k = 0; k < keys.size(); ++k) {
                    if (keys[k].value(p) == 0.0) continue;
                    const auto first = regions.keys.begin() + region.firstKey;
                    EXPECT_TRUE(std::binary_search(first, first + region.keyCount, k)) << "key " << k;
                }
            }
            EXPECT_TRUE(held) << p;
        }
    }
}

TEST(SurfaceRegions, KeepOnlyTheShellOfALoneSphere)
{
    // A lone sphere's surface is the sphere of radius ρ = R·√q*; every kept
    // box must come within its diagonal of it, and there are about as many
    // as the sphere's area needs.
    Key key = lone(Shape::Sphere, KernelType::Quartic);
    const double magic = 0.5;
    const double rho = key.axes[0] * std::sqrt(key.kernel.inverse(magic));
    RegionSettings settings;
    settings.voxelSize = 0.25;
    const SurfaceRegions regions = findSurfaceRegions({key}, magic, settings);
    const double side = settings.regionVoxels * settings.voxelSize;
    for (const SurfaceRegion& region : regions.regions) {
        const double distance = std::abs((region.bounds.getCenter() - key.center).length() - rho);
        EXPECT_LE(distance, side * std::sqrt(3.0)) << region.bounds;
    }
    const double shellBoxes = 4.0 * M_PI * rho * rho / (side * side);
    EXPECT_GT(double(regions.regions.size()), shellBoxes);
    EXPECT_LT(double(regions.regions.size()), 4.0 * shellBoxes);
}

TEST(SurfaceRegions, TakeACoarserLatticeRatherThanMoreRegionsThanAsked)
{
    // A lone sphere at a fine voxel size: about 3500 leaf regions. Asked for
    // at most 1000, the lattice doubles until they fit, and the coarser
    // regions still hold every surface point with its keys.
    Key key = lone(Shape::Sphere, KernelType::Quartic);
    const double magic = 0.5;
    RegionSettings settings;
    settings.voxelSize = 0.05;
    const SurfaceRegions fine = findSurfaceRegions({key}, magic, settings);
    ASSERT_GT(fine.regions.size(), 3000u);
    EXPECT_THROW(findSurfaceRegions({key}, magic, settings, 1000.0), TooManyLeaves);
    const SurfaceRegions coarse = findSurfaceRegionsWithin({key}, magic, settings, 1000.0);
    ASSERT_FALSE(coarse.regions.empty());
    EXPECT_LE(coarse.regions.size(), 1000u);
    for (const Vec3d& p : surfacePoints({key}, magic, 200)) {
        EXPECT_TRUE(std::any_of(coarse.regions.begin(), coarse.regions.end(), [&](const SurfaceRegion& r) {
            return contains(r.bounds, p);
        })) << p;
    }
    // Within a budget the lattice is the leaves', region for region.
    const SurfaceRegions same = findSurfaceRegionsWithin({key}, magic, settings, 1e6);
    ASSERT_EQ(same.regions.size(), fine.regions.size());
    for (std::size_t i = 0; i < same.regions.size(); ++i) {
        EXPECT_EQ(same.regions[i].bounds, fine.regions[i].bounds);
    }
}

TEST(SurfaceRegions, IdenticalAtOneAndTwoThreads)
{
    const std::vector<Key> keys = mixedScene();
    RegionSettings settings;
    settings.voxelSize = 0.3;
    SurfaceRegions one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = findSurfaceRegions(keys, 0.5, settings);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = findSurfaceRegions(keys, 0.5, settings);
    }
    ASSERT_EQ(one.regions.size(), two.regions.size());
    EXPECT_EQ(one.keys, two.keys);
    for (std::size_t i = 0; i < one.regions.size(); ++i) {
        EXPECT_EQ(one.regions[i].bounds, two.regions[i].bounds);
        EXPECT_EQ(one.regions[i].firstKey, two.regions[i].firstKey);
    }
}

TEST(SurfaceRegions, RefusesMoreThanTheMemoryLimit)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.axes = Vec3d(1000.0);
    RegionSettings settings;
    settings.voxelSize = 0.001;
    settings.maxMemoryBytes = double(1ull << 30);
    EXPECT_THROW(findSurfaceRegions({key}, 0.5, settings), MemoryLimitError);
    settings.regionVoxels = 6;
    EXPECT_THROW(findSurfaceRegions({key}, 0.5, settings), InputError);
}

TEST(SurfaceRegions, ManyKeysAreRefusedOnTheirCellListsAndTheirKeyLists)
{
    // Small keys are not refused on a guess from their boxes (a fluid's
    // cover its volume): what they build is counted instead. Long, thin
    // keys among many tiny ones reach hundreds of root cells each, and
    // those lists are checked before they are made; keys that overlap by
    // the hundred make leaves whose key lists are counted with the leaves.
    std::vector<Key> keys;
    for (int i = 0; i < 3000; ++i) {
        Key tiny = lone(Shape::Sphere, KernelType::Wyvill);
        tiny.axes = Vec3d(0.02);
        tiny.center = Vec3d(0.1 * (i % 50), 0.1 * (i / 50), -5.0);
        keys.push_back(tiny);
    }
    for (int i = 0; i < 1000; ++i) {
        Key thin = lone(Shape::Superellipsoid, KernelType::Wyvill, 2.0);
        thin.axes = Vec3d(0.01, 0.01, 2.0);
        thin.center = Vec3d(0.1 * (i % 40), 0.1 * (i / 40), 0.0);
        keys.push_back(thin);
    }
    RegionSettings settings;
    settings.voxelSize = 0.01;
    settings.maxMemoryBytes = 2e6;
    try {
        findSurfaceRegions(keys, 0.5, settings);
        ADD_FAILURE() << "not refused";
    } catch (const MemoryLimitError& e) {
        EXPECT_NE(std::string(e.what()).find("(cell, key) pairs"), std::string::npos) << e.what();
    }

    std::vector<Key> dense;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j)
            for (int k = 0; k < 12; ++k) {
                Key key = lone(Shape::Sphere, KernelType::Wyvill);
                key.axes = Vec3d(0.5);
                key.center = Vec3d(i, j, k) * 0.04;
                dense.push_back(key);
            }
    settings.voxelSize = 0.05;
    settings.maxMemoryBytes = 0.0;
    const SurfaceRegions all = findSurfaceRegions(dense, 0.5, settings);
    ASSERT_GT(all.regions.size(), 0u);
    // The regions alone fit the limit below; with their key lists they do not.
    settings.maxMemoryBytes = 2.0 * 256.0 * double(all.regions.size());
    EXPECT_THROW(findSurfaceRegions(dense, 0.5, settings), MemoryLimitError);
}

TEST(SurfaceRegions, ClipHandlesRaysAlongASlab)
{
    // A direction component of ±0 (an axis-aligned light negated) with the
    // origin on the box's face: the ray runs in the face's plane.
    const BBoxd box(Vec3d(0.0), Vec3d(1.0));
    double t0, t1;
    for (double zero : {0.0, -0.0}) {
        for (double x : {0.0, 0.5, 1.0}) {
            EXPECT_TRUE(clipRayToBox(box, Vec3d(x, -1.0, 0.5), Vec3d(zero, 1.0, 0.0), 0.0, 10.0, t0, t1)) << x;
            EXPECT_DOUBLE_EQ(t0, 1.0);
            EXPECT_DOUBLE_EQ(t1, 2.0);
        }
        EXPECT_FALSE(clipRayToBox(box, Vec3d(1.5, -1.0, 0.5), Vec3d(zero, 1.0, 0.0), 0.0, 10.0, t0, t1));
    }
    EXPECT_TRUE(clipRayToBox(box, Vec3d(-1.0, 0.5, 0.5), Vec3d(1.0, 0.0, 0.0), 0.0, 10.0, t0, t1));
    EXPECT_DOUBLE_EQ(t0, 1.0);
    EXPECT_FALSE(clipRayToBox(box, Vec3d(-1.0, 0.5, 0.5), Vec3d(-1.0, 0.0, 0.0), 0.0, 10.0, t0, t1));
}
