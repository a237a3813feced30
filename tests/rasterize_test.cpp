// The rasteriser against brute force at every voxel, its sparsity, its
// determinism across thread counts, and its refusal of scenes too big to fit.

#include "test_util.h"

#include <softvdb/grid/Rasterize.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <random>

using namespace softvdb;
using namespace softvdb::test;

TEST(Rasterize, EveryVoxelEqualsTheBruteForceSum)
{
    const std::vector<Key> keys = mixedScene();
    const double h = 0.4;
    RasterSettings settings;
    settings.voxelSize = h;
    const openvdb::FloatGrid::Ptr field = buildField(keys, settings);
    EXPECT_EQ(field->getName(), "field");
    EXPECT_EQ(field->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(field->background(), 0.0f);

    const auto accessor = field->getConstAccessor();
    const openvdb::CoordBBox box = indexBoxOf(keys, h);
    std::size_t checked = 0, nonZero = 0;
    for (auto it = box.begin(); it != box.end(); ++it) {
        const openvdb::Coord ijk = *it;
        const Vec3d x = Vec3d(ijk.x(), ijk.y(), ijk.z()) * h;
        double brute = 0.0, magnitude = 0.0;
        for (const Key& key : keys) {
            const double v = key.value(x);
            brute += v;
            magnitude += std::abs(v);
        }
        // Each key's term is rounded to float and the terms summed in float:
        // a few float epsilons of the summed magnitudes.
        EXPECT_NEAR(accessor.getValue(ijk), brute, 4e-7 * (magnitude + 1e-30) * keys.size()) << ijk;
        // Active exactly where some key contributes.
        EXPECT_EQ(accessor.isValueOn(ijk), magnitude > 0.0) << ijk;
        ++checked;
        nonZero += magnitude > 0.0;
    }
    EXPECT_GT(nonZero, checked / 20);
}

TEST(Rasterize, KeyTouchesOnlyItsBox)
{
    Key key = lone(Shape::Superellipsoid, KernelType::Quartic, 2.0);
    key.worldFromLocal = rotationFromDegrees(Vec3d(20.0, 30.0, 40.0));
    key.center = Vec3d(3.3, -1.1, 0.7);
    const double h = 0.5;
    const openvdb::FloatGrid::Ptr grid = rasterizeKey(key, h);
    std::size_t active = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord ijk = it.getCoord();
        const Vec3d local = key.localFromWorld(Vec3d(ijk.x(), ijk.y(), ijk.z()) * h);
        for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(local[a]), key.axes[a]);
        ++active;
    }
    // Close to the volume inside g < 1 over h³ (the superellipsoid n = 2 is an ellipsoid).
    const double expected = 4.0 / 3.0 * M_PI * 10 * 10 * 15 / (h * h * h);
    EXPECT_NEAR(double(active), expected, 0.02 * expected);
}

TEST(Rasterize, IdenticalAtOneAndTwoThreads)
{
    const std::vector<Key> keys = mixedScene();
    RasterSettings settings;
    settings.voxelSize = 0.3;
    openvdb::FloatGrid::Ptr one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = buildField(keys, settings);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = buildField(keys, settings);
    }
    ASSERT_EQ(one->tree().leafCount(), two->tree().leafCount());
    ASSERT_EQ(one->activeVoxelCount(), two->activeVoxelCount());
    auto b = two->tree().cbeginLeaf();
    for (auto a = one->tree().cbeginLeaf(); a; ++a, ++b) {
        ASSERT_TRUE(b);
        ASSERT_EQ(a->origin(), b->origin());
        ASSERT_EQ(std::memcmp(a->buffer().data(), b->buffer().data(), sizeof(float) * a->SIZE), 0) << a->origin();
        ASSERT_EQ(a->getValueMask(), b->getValueMask());
    }
}

TEST(Rasterize, RefusesAFieldTooBigForTheLimit)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.axes = Vec3d(1.0e4); // 8e12 voxels at h = 1: terabytes
    RasterSettings settings;
    settings.voxelSize = 1.0;
    try {
        buildField({key}, settings);
        FAIL() << "no error";
    } catch (const MemoryLimitError& e) {
        EXPECT_GT(e.neededBytes(), 1e12);
        EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos);
    }
    // The same key fits under a generous limit at a coarse voxel size.
    settings.voxelSize = 1000.0;
    EXPECT_NO_THROW(buildField({key}, settings));
}

TEST(Rasterize, RefusesIndicesBeyondOpenVdbsRange)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.center = Vec3d(1e12, 0.0, 0.0);
    EXPECT_THROW(estimateRaster({key}, 0.1), InputError);
}

TEST(Rasterize, EstimateCountsBoxVoxels)
{
    const Key key = lone(Shape::Superellipsoid, KernelType::Quartic);
    // Centres h·i with |i·h| ≤ 10 (and 15): 81 × 81 × 121 at h = 0.25.
    const RasterEstimate estimate = estimateRaster({key, key}, 0.25);
    EXPECT_EQ(estimate.keyVoxels, 2ull * 81 * 81 * 121);
    EXPECT_EQ(estimate.largestKeyVoxels, 81ull * 81 * 121);
}
